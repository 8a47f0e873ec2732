"""One module per ``multicopter`` sub-command.

Each module defines ``HELP`` (one line), ``add_arguments(parser)`` and
``run(args) -> int``; :mod:`multicopter.cli` registers every module listed in
:data:`COMMANDS` that exists, so a command appears when its module lands.
"""

COMMANDS = [
    "reproduce",
    "optimize",
    "calibrate",
    "export",
    "simulate",
    "explain",
    "audit",
    "catalog",
    "sweep",
    "pareto",
    "approximation",
]
