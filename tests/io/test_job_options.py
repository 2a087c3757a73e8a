#!/usr/bin/python3
"""jobs/common.sh's same_options: a scan re-run into a directory that holds a run made with other options
fails and names the option (before it, such runs were skipped or extended silently); the same options,
options the configuration does not store and the run length pass; numbers compare as numbers (1e-2 =
0.01), strings and booleans as such; a directory without results passes."""
import os
import subprocess
import sys
import tempfile

import h5py

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def check(d, *args):
    """Exit status and stderr of same_options DIR ARGS... run through jobs/common.sh."""
    env = dict(os.environ, MODEL="md", OUTDIR=os.path.join(d, "out"), EXE="/bin/true")
    script = f'source "{ROOT}/jobs/common.sh"; same_options "$@"'
    p = subprocess.run(["bash", "-c", script, "same_options", d, *args], env=env, capture_output=True, text=True)
    return p.returncode, p.stderr


sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
from checks import expect, finish  # noqa: E402


with tempfile.TemporaryDirectory() as d:
    run = os.path.join(d, "gamma-2.3")
    os.makedirs(run)
    rc, _ = check(run, "-gamma", "2.3")
    expect(rc == 0, "a directory without results passes")
    with h5py.File(os.path.join(run, "results.h5"), "w") as f:
        f.create_group("config").attrs.update({"gamma": 2.3, "cont_dx": 2.0, "cont_initial_noise": 0.01,
                                                "cont_restitution_law": "bizon_thermal", "md_ceiling_wall": True,
                                                "transient_cycles": 12, "fstar": 0.38})
    same = ["-options_file_yaml", "scene.yaml", "-gamma", "2.3", "-fstar", "0.38", "-cont_initial_noise", "1e-2",
            "-cont_restitution_law", "bizon_thermal", "-md_ceiling_wall", "true", "-transient_cycles", "40",
            "-not_stored", "5"]
    rc, err = check(run, *same)
    expect(rc == 0, f"the same options pass: {err}")
    rc, err = check(run, *same, "-cont_dx", "1")
    expect(rc == 1 and "-cont_dx 1 (the run there has 2.0)" in err, f"dx named: {err}")
    rc, err = check(run, "-fstar", "0.4174", "-cont_restitution_law", "constant")
    expect(rc == 1 and "-fstar 0.4174" in err and "-cont_restitution_law constant" in err, f"two named: {err}")
    rc, err = check(run, "-md_ceiling_wall", "false")
    expect(rc == 1 and "-md_ceiling_wall false" in err, f"boolean: {err}")
    rc, err = check(run, "-gamma", "-2.3")
    expect(rc == 1 and "-gamma -2.3" in err, f"a negative value is a value: {err}")

finish()
