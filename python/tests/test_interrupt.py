"""Ctrl-C interrupts a long sweep: SIGINT to a process running one raises KeyboardInterrupt
there within a few seconds (the sweep stops between values, the worker is joined)."""

import signal
import subprocess
import sys
import time

from conftest import REPO, SEED

# The child installs Python's own SIGINT handler (KeyboardInterrupt) itself: a process started
# from a background job (`cmd &` in a script, nohup) inherits SIGINT ignored, Python then keeps
# it ignored, and the signal would never reach the sweep (the test timed out that way when
# `.ci/run` itself ran in the background).
CHILD = f"""
import signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
import facegear
design = facegear.Design.from_toml({str(SEED)!r})
table = {str(SEED.parent / 'seed-helicopter-stiffness-synthetic.csv')!r}
print("started", flush=True)
t0 = time.monotonic()
try:
    # 20000 values of 400 periods each: minutes of work, far longer than the test waits.
    facegear.sweep(design, table, "speed-rpm", start=3000, stop=12000, steps=20000,
                   max_transient_periods=0)
except KeyboardInterrupt:
    print(f"interrupted {{time.monotonic() - t0:.2f}}", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_sweep_within_seconds():
    p = subprocess.Popen([sys.executable, "-c", CHILD], cwd=REPO, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started", p.stderr.read()
        time.sleep(1.5)  # well inside the sweep
        assert p.poll() is None, "the sweep ended before the signal"
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=20)
        waited = time.monotonic() - sent
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 3, (p.returncode, out, err)
    assert out.startswith("interrupted"), out
    # The values running when the signal came finish (each well under a second here); no
    # new one starts. 5 s leaves room for a loaded 2-core machine.
    assert waited < 5.0, f"{waited:.2f} s from SIGINT to exit"


def test_a_sweep_releases_the_gil():
    """Python threads run while a sweep computes: with the GIL held the loop below would not
    tick at all until the sweep returned."""
    import threading

    import facegear

    design = facegear.Design.from_toml(SEED)
    table = str(SEED.parent / "seed-helicopter-stiffness-synthetic.csv")
    done = threading.Event()
    result = {}

    def work():
        t0 = time.monotonic()
        result["sweep"] = facegear.sweep(design, table, "speed-rpm", start=3000, stop=12000,
                                         steps=40, max_transient_periods=0)
        result["seconds"] = time.monotonic() - t0
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.005)
    worker.join()
    assert len(result["sweep"]["value"]) == 40
    # At least a fifth of the ticks the sweep's duration allows (sleep overshoots on a loaded
    # machine); a held GIL gives one or two.
    expected = result["seconds"] / 0.005
    assert ticks >= max(10, 0.2 * expected), (ticks, result["seconds"])
