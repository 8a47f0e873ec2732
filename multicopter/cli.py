"""The ``multicopter`` command: one sub-command per module of :mod:`multicopter.commands`.

Exit status: 0 when the command ran, 2 for bad input or arguments (one line on
stderr, no traceback). Each command checks its arguments, paths and files
(:mod:`multicopter.validate`) before it builds or solves anything.

A command's ``--help`` prints its module docstring, written in reST for the API
documentation; :func:`plain_text` drops the markup (roles, literals) first.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from milp import MilpError

from .commands import COMMANDS
from .errors import UserInputError

_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``([^`]+)``")
_INTERPRETED = re.compile(r"`([^`]+)`")


def plain_text(text: str) -> str:
    """``text`` with its reST markup dropped, for a terminal.

    ``:mod:`multicopter.sweep``` and ``:func:`~multicopter.sweep.parse_grid``` become
    ``multicopter.sweep`` and ``parse_grid``; ````--payload```` and ```x``` become ``--payload``
    and ``x``.
    """

    def role(match: re.Match[str]) -> str:
        target = match.group(1)
        return target.rsplit(".", 1)[-1] if match.group(0).count("~") else target

    text = _ROLE.sub(role, text)
    text = _LITERAL.sub(r"\1", text)
    return _INTERPRETED.sub(r"\1", text)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's default exit status is already 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command that is built."""
    parser = _Parser(
        prog="multicopter",
        description=(
            "Choose a multicopter's propeller, motor and battery from datasheets by "
            "mixed-integer programming, reproducing 'Multicopter Design Optimization and "
            "Validation'."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"multicopter.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"multicopter.commands.{name}":
                continue  # not built yet
            raise
        # argparse %-formats help strings: "63 % rise time" would print its action's dict.
        p = sub.add_parser(name, help=plain_text(module.HELP).replace("%", "%%"),
                           description=plain_text(module.__doc__ or ""))
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except (UserInputError, MilpError) as exc:
        message = " ".join(str(exc).splitlines())  # one line, whatever the message holds
        print(f"multicopter {args.command}: error: {message}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
