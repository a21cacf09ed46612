"""The searches and contractions release the GIL, and Ctrl-C (SIGINT) ends them with
KeyboardInterrupt within a second: a child interpreter starts a 60 s search (or a longer
contraction), the test sends it SIGINT."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import networkx as nx
import pytest

import kspin.maxcut as maxcut

SEARCHES = {
    # A 6 x 6 lattice of tensors: auto runs the partition search for the whole time limit.
    "tnco.plan": """
        import kspin.tnco as tnco
        terms = {(r, c): [] for r in range(6) for c in range(6)}
        for k, (r, c) in enumerate(list(terms)):
            for n in ((r + 1, c), (r, c + 1)):
                if n in terms:
                    terms[(r, c)].append((r, c, n))
                    terms[n].append((r, c, n))
        sizes = {label: 2 for term in terms.values() for label in term}
        search = lambda: tnco.plan(list(terms.values()), [], sizes, time_limit=60)
    """,
    # An 8 x 8 lattice of bond 4 in slices of 2^8 elements: over a minute of slices.
    "tnco.contract": """
        import numpy as np, kspin.tnco as tnco
        terms = {(r, c): [] for r in range(8) for c in range(8)}
        for (r, c) in list(terms):
            for n in ((r + 1, c), (r, c + 1)):
                if n in terms:
                    terms[(r, c)].append((r, c, n))
                    terms[n].append((r, c, n))
        letters = {}
        equation = ",".join("".join(letters.setdefault(l, chr(0x100 + len(letters))) for l in t) for t in terms.values()) + "->"
        arrays = [np.ones((4,) * len(t)) for t in terms.values()]
        search = lambda: tnco.contract(equation, *arrays, max_width=8, method="greedy")
    """,
    "maxcut.solve": """
        import networkx as nx, kspin.maxcut as maxcut
        graph = nx.gnm_random_graph(400, 2000, seed=1)
        search = lambda: maxcut.solve(graph, time_limit=60)
    """,
    "maxcut.solve_qubo": """
        import numpy as np, kspin.maxcut as maxcut
        q = np.random.default_rng(1).integers(-3, 4, size=(300, 300))
        search = lambda: maxcut.solve_qubo(q, sense="maximize", time_limit=60)
    """,
}


@pytest.mark.parametrize("name", sorted(SEARCHES))
def test_sigint_stops_a_search_with_keyboard_interrupt(name):
    script = textwrap.dedent(SEARCHES[name]) + textwrap.dedent("""
        import sys, time
        print("ready", flush=True)
        start = time.monotonic()
        try:
            search()
        except KeyboardInterrupt:
            print(f"KeyboardInterrupt after {time.monotonic() - start:.3f} s", flush=True)
            sys.exit(0)
        print("not interrupted", flush=True)
        sys.exit(1)
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=os.environ.copy())
    try:
        assert child.stdout.readline() == "ready\n"
        time.sleep(0.3)  # the search is running
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=20)
        stopped = time.monotonic() - sent
    finally:
        child.kill()
    assert child.returncode == 0, out + err
    assert out.startswith("KeyboardInterrupt after"), out + err
    assert stopped < 1.0, f"{name} took {stopped:.2f} s to stop after SIGINT"


def test_a_search_releases_the_gil():
    # While one thread searches for 0.5 s, another one runs Python code: as many ticks as beside a
    # time.sleep(0.5) of the main thread, measured just before on the same load.
    def ticks_during(work):
        ticks = 0
        done = threading.Event()

        def count():
            nonlocal ticks
            while not done.is_set():
                ticks += 1

        counter = threading.Thread(target=count)
        counter.start()
        start = time.monotonic()
        work()
        elapsed = time.monotonic() - start
        done.set()
        counter.join()
        return ticks, elapsed

    baseline, _ = ticks_during(lambda: time.sleep(0.5))
    ticks, elapsed = ticks_during(lambda: maxcut.solve(nx.petersen_graph(), time_limit=0.5))
    assert elapsed >= 0.5
    # Held by the search, the GIL would leave the counter the switch interval (5 ms) per 50 ms
    # poll, about a tenth of the baseline; released, about all of it (less where the cores are busy).
    assert ticks > 0.25 * baseline, (ticks, baseline)
