"""The ``multicopter`` command: one sub-command per module of :mod:`multicopter.commands`.

Exit status: 0 when the command ran, 2 for bad input or arguments (one line on
stderr, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from milp import MilpError

from .commands import COMMANDS
from .errors import UserInputError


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
        p = sub.add_parser(name, help=module.HELP.replace("%", "%%"), description=module.__doc__)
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
        print(f"multicopter {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
