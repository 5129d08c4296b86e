"""Long calls release the GIL and stop cleanly on Ctrl-C."""
import os
import subprocess
import sys
import textwrap
import threading
import time

import ftquad


def test_batch_releases_the_gil():
    base = ftquad.Scenario.paper().override("simulation.t_end=3")
    done = threading.Event()
    result = {}

    def work():
        result["b"] = ftquad.simulate_batch(base, overrides=[{"gains.mu": 1.01 + 0.001 * k} for k in range(64)])
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():  # pure Python in this thread while the batch flies
        ticks += 1
        time.sleep(0.001)
    t.join()
    assert result["b"].shape == (64,)
    assert ticks > 10  # with the GIL held the whole time this loop would not have run


def test_ctrl_c_stops_a_long_batch():
    script = textwrap.dedent("""
        import os, signal, sys, threading, time
        import ftquad
        base = ftquad.Scenario.paper()          # 50 s flights: about 4 s of work per 128 instances
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.monotonic()
        try:
            ftquad.simulate_batch(base, overrides=[{"gains.mu": 1.01 + 1e-4 * k} for k in range(4096)])
            print("finished", time.monotonic() - t0)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic() - t0)
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ))
    assert p.returncode == 0, p.stderr
    word, seconds = p.stdout.split()
    assert word == "interrupted"
    assert float(seconds) < 10  # the whole batch takes minutes; one block is a fraction of a second
