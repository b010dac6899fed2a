"""A TOML file of options as command-line arguments, for the launcher (tools/launch): each key is an option's long name, as in the C++ programs' --options-file
(CLI11 reads the same file there): `tube-radius = 8` is --tube-radius 8, `motor-scale = [0.95,
1, 1.03, 0.97]` is --motor-scale 0.95,1,1.03,0.97, `esc-chain = true` is the flag. What the
command line gives wins.

usage: python3 options_file.py FILE -- ARG...   (NUL-separated arguments on stdout)
"""
import sys
import tomllib


def value_text(v):
    if isinstance(v, float) and v == int(v) and abs(v) < 1e15:
        return repr(v)
    return str(v)


class OptionsFileError(Exception):
    pass


def expand(path, given):
    """The file's options that `given` does not name, then `given`."""
    try:
        with open(path, "rb") as f:
            table = tomllib.load(f)
    except OSError as e:
        raise OptionsFileError(f"{path}: cannot be read: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        raise OptionsFileError(f"{path}: TOML syntax: {e}")
    names_given = {a.split("=", 1)[0] for a in given if a.startswith("--")}
    out = []
    for key, v in table.items():
        option = f"--{key}"
        if isinstance(v, dict):
            raise OptionsFileError(f"{path}: key '{key}': a table; options files are flat "
                                   "(key = value)")
        if option in names_given or key == "options-file":
            continue
        if isinstance(v, bool):
            if v:
                out.append(option)
            continue
        if isinstance(v, list):
            if not v or any(isinstance(x, (list, dict, bool)) for x in v):
                raise OptionsFileError(f"{path}: key '{key}': a list of numbers or words, got "
                                       f"{v!r}")
            out += [option, ",".join(value_text(x) for x in v)]
            continue
        out += [option, value_text(v)]
    return out + list(given)


def main():
    if len(sys.argv) < 3 or sys.argv[2] != "--":
        sys.exit("usage: options_file.py FILE -- ARG...")
    try:
        args = expand(sys.argv[1], sys.argv[3:])
    except OptionsFileError as e:
        sys.exit(str(e))
    sys.stdout.write("".join(a + "\0" for a in args))


if __name__ == "__main__":
    main()
