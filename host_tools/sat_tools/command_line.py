"""What the console scripts share on their command lines, so that they behave alike:

    ToolParser         argparse with every usage error in one line on stderr, exit 2, `(see
                       PROG --help)`; an unknown option is named (`unrecognized arguments:
                       --bogus`) even where an argument is missing too
    input_file(text)   a file named on the command line; a bare name that is no file here
                       but one of the package's data files (measured_example.csv) is that file
    output_file(...)   an output file's check before any work: its folder must exist, it must
                       not be a folder (InputError, one line naming the option and the folder)
    output_folder(...) an output folder (sat-host sweep --out): made now, with its parents
    read_text(...)     an input file's text (UTF-8, a BOM allowed): anything else, a missing
                       file or a folder is one InputError naming the file

The rule the tools follow: an option that names an output *folder* may create it; an option
that names an output *file* never creates its folder (a typo in a path is refused, not made).
"""
from __future__ import annotations

import argparse
import pathlib
import re
import sys

from . import resources

_NEGATIVE_NUMBER = re.compile(r"^-\d+$|^-\d*\.\d+([eE][-+]?\d+)?$")
_MISSING = ("the following arguments are required", "one of the arguments")


class InputError(ValueError):
    """A file named on the command line that cannot be read or written: one line, exit 2."""


class ToolParser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line `PROG: message (see PROG --help)`
    with exit status 2 (argparse's own), its subcommands' parsers too. argparse reports a
    missing argument before an unknown option (`sat-host --bogus`: "the following arguments
    are required: command"); this one names the unknown option then: it keeps the option
    strings added to it (and to its groups) and the words it parsed."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        self._known: set[str] = set()
        self._words: list[str] = []
        super().__init__(*args, **kwargs)

    def error(self, message: str):
        if message.startswith(_MISSING):
            unknown = self.unknown_options(self._words)
            if unknown:
                message = f"unrecognized arguments: {' '.join(unknown)}"
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")

    def parse_known_args(self, args=None, namespace=None):
        self._words = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(self._words, namespace)

    def add_argument(self, *args, **kwargs):
        action = super().add_argument(*args, **kwargs)
        self._known.update(action.option_strings)
        return action

    def add_argument_group(self, *args, **kwargs):
        return self._tracked(super().add_argument_group(*args, **kwargs))

    def add_mutually_exclusive_group(self, **kwargs):
        return self._tracked(super().add_mutually_exclusive_group(**kwargs))

    def _tracked(self, group):
        """group, its add_argument recording the option strings here (a group adds its
        arguments to this parser without calling its add_argument)."""
        add, known, parser = group.add_argument, self._known, self

        def add_argument(*args, **kwargs):
            action = add(*args, **kwargs)
            known.update(action.option_strings)
            return action

        nested = group.add_mutually_exclusive_group
        group.add_argument = add_argument
        group.add_mutually_exclusive_group = lambda **kw: parser._tracked(nested(**kw))
        return group

    def unknown_options(self, words: list[str]) -> list[str]:
        """The words (up to `--`) that look like options this parser does not have (a long
        option may be abbreviated, as argparse allows; a negative number is a value)."""
        out = []
        for word in words:
            if word == "--":
                break
            if not word.startswith("-") or word == "-" or _NEGATIVE_NUMBER.match(word):
                continue
            if word.startswith("--"):
                name = word.split("=", 1)[0]
                if name in self._known or (self.allow_abbrev and any(
                        k.startswith(name) for k in self._known if k.startswith("--"))):
                    continue
            elif word[:2] in self._known:
                continue
            out.append(word)
        return out


def input_file(text: str) -> pathlib.Path:
    """A file given on the command line; a bare name that is no file here but one of the
    package's data files (resources.data_file: measured_example.csv) is that file."""
    path = pathlib.Path(text)
    if path.exists() or path.name != text:
        return path
    try:
        return resources.data_file(text)
    except FileNotFoundError:
        return path  # the reader names the missing file


def read_text(path: pathlib.Path | str, what: str = "a text file") -> str:
    """The text of an input file (UTF-8; a byte order mark is dropped). InputError, one line
    naming the file, for a missing or unreadable file, a folder, other bytes than UTF-8 text
    (a binary file, another encoding) and NUL bytes."""
    path = pathlib.Path(path)
    try:
        data = path.read_bytes()
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, not {what}") from None
    except OSError as exc:
        raise InputError(f"{path}: {exc.strerror or exc}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not {what} in UTF-8 (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start}: a binary file, or another encoding)") from None
    if "\0" in text:
        raise InputError(f"{path}: not {what} (a NUL byte at offset {text.index(chr(0))}: a "
                         "binary file)")
    return text


def output_file(path: pathlib.Path | str, option: str) -> pathlib.Path:
    """An output file named by option, checked before any work: its folder exists and it is
    not itself a folder; InputError (one line naming the option and the folder) otherwise.
    The folder is never made."""
    path = pathlib.Path(path)
    folder = path.parent
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{option} {path}: {folder} is not a folder")
    if not folder.is_dir():
        raise InputError(f"{option} {path}: no such folder {folder} (an output file's folder "
                         "is not made: make it first)")
    if path.is_dir():
        raise InputError(f"{option} {path}: is a folder (give a file name)")
    return path


def output_folder(path: pathlib.Path | str, option: str) -> pathlib.Path:
    """An output folder named by option, made now with its parents (before any work, so
    that one that cannot be made is refused in one line, InputError)."""
    path = pathlib.Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise InputError(f"{option} {path}: {path} is not a folder") from None
    except OSError as exc:
        raise InputError(f"{option} {path}: cannot make the folder {path}: "
                         f"{exc.strerror or exc}") from None
    return path
