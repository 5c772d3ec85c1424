"""What the test scripts beside this file share: `hot` and the work directory from the command line
(SCRIPT HOT_BINARY WORK_DIR), and `run(*args)`, the hot binary run quietly (a failure raises, with its stderr)."""
import os
import subprocess
import sys

hot, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)


def run(*args):
    subprocess.run([hot, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
