"""`python -m kitcomp ...`: the kitcomp command, for an environment whose scripts folder is not
on the PATH."""

from kitcomp.cli import main

main(prog_name="kitcomp")
