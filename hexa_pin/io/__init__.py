"""Files in and out: atomic writes that refuse what is not ours (`files`), one owner per
output (`locks`), a description package's manifest (`package_files`), the memory budget
(`budget`) and bounded readers of input files (`inputs`)."""
