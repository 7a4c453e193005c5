"""One module per `hexa-pin` subcommand; shared argument handling in `_common`."""
