"""Process exit codes of the ``scara-tui`` commands (documented in the README)."""

OK = 0            #: success (every gate passed)
GATE_FAILED = 1   #: the run finished but a --max-* gate was exceeded
PROGRAM_ERROR = 2 #: the program, a points/robot/workcell file or an argument is wrong
INTERNAL_ERROR = 3  #: a bug in scara-tui (please report it)
INTERRUPTED = 130   #: stopped with Ctrl-C
OUTPUT_CLOSED = 141  #: the reader of the output went away (e.g. ``| head``), as 128 + SIGPIPE
