"""Viewers. `meshcat_scene` is the only module that imports meshcat; import it lazily."""
