"""Long runs release the GIL and stop on Ctrl-C."""

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import stickslip as ss
from conftest import ROOT

QUAD = ROOT / "problems" / "pzt5a_brass_quad.toml"


def one_run():
    # the formula model on one thread, enough starts for about a second
    ss.Problem.load(QUAD).optimize(model="formula", starts=600, threads=1, validate=False)


def timed_run(spans, i):
    start = time.perf_counter()
    one_run()
    spans[i] = (start, time.perf_counter())


def test_two_python_threads_run_at_the_same_time():
    # holding the GIL, the second call could not start before the first ended: the two
    # spans would not overlap at all; released, they overlap nearly whole
    spans = [None, None]
    threads = [threading.Thread(target=timed_run, args=(spans, i)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = spans
    overlap = min(a1, b1) - max(a0, b0)
    assert overlap > 0.8 * min(a1 - a0, b1 - b0), spans


def test_the_interpreter_runs_while_the_engine_works():
    # a Python loop on the calling side keeps ticking while a run goes on in a thread: no
    # gap longer than a few of the waiter's 50 ms slices
    spans = [None]
    worker = threading.Thread(target=timed_run, args=(spans, 0))
    worker.start()
    ticks = []
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.005)
    worker.join()
    assert len(ticks) > 10
    assert max(b - a for a, b in zip(ticks, ticks[1:])) < 0.25


def test_two_runs_on_two_cores_take_about_the_time_of_one():
    cores = os.cpu_count() or 1
    if cores < 2 or os.getloadavg()[0] > cores - 1.5:
        pytest.skip("needs two cores free of other work (load average %.1f)" % os.getloadavg()[0])
    start = time.perf_counter()
    one_run()
    alone = time.perf_counter() - start
    spans = [None, None]
    threads = [threading.Thread(target=timed_run, args=(spans, i)) for i in range(2)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    both = time.perf_counter() - start
    # serialised they would take 2x; in parallel about 1x (1.6x: room for noise)
    assert both < 1.6 * alone, f"one run {alone:.2f} s, two at once {both:.2f} s"


CHILD = f"""
import sys, time
import stickslip as ss
prob = ss.Problem.load({str(QUAD)!r})
print("started", flush=True)
try:
    prob.optimize(model="simulation")   # about 10 s on two cores
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", time.time(), flush=True)
"""


def test_ctrl_c_interrupts_a_long_run_within_a_second():
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, text=True,
                             cwd=ROOT)
    assert child.stdout.readline().strip() == "started"
    time.sleep(0.5)
    sent = time.time()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=30)
    words = out.split()
    assert words[0] == "interrupted", out
    assert float(words[1]) - sent < 1.0, f"KeyboardInterrupt {float(words[1]) - sent:.2f} s after SIGINT"
    assert child.returncode == 0
