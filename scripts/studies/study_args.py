"""Command-line arguments of the study scripts: positionals, options that take a value (--csv OUT)
and flags (--json), in any order."""


def parse(argv, options=(), flags=()):
    """(positionals, {option: value or None}, {flag: bool}) from argv (without the program name)."""
    args = list(argv)
    values = {o: None for o in options}
    for o in options:
        if o in args:
            i = args.index(o)
            if i + 1 >= len(args):
                raise SystemExit("%s needs a value" % o)
            values[o] = args[i + 1]
            del args[i:i + 2]
    present = {f: f in args for f in flags}
    return [a for a in args if a not in flags], values, present
