"""The command line: one thin click command per module; only this package prints or exits."""
