"""One `anv1` run into its own folder, for the measurement scripts beside this file (track_policies.py,
flappy_policies.py): a folder that holds a finished run (summary.json) is kept and not rerun, so an
interrupted measurement resumes; one left half-written is started over."""
import os
import shutil
import subprocess


def run_once(cmd, folder):
    """Runs `cmd` (a list, ending in `--out folder`) unless `folder` holds a finished run; stderr goes
    to folder.log. RuntimeError naming the log when the run fails."""
    if os.path.exists(os.path.join(folder, "summary.json")):
        return
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(os.path.dirname(folder), exist_ok=True)
    with open(folder + ".log", "w") as log:
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=log)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {r.returncode} (see {folder}.log)")
