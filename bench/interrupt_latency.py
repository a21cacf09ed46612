#!/usr/bin/env python3
"""Ctrl-C latency (issue 26): how long kspin-maxcut on Gset G81 and kspin-tnco on Sycamore m20 take
from a SIGINT to their exit, with the best result so far written.

    python3 bench/interrupt_latency.py [--build build-o3] [--data ../shared/data] [--moments 3,7,15,30]
                                       [--signal INT|TERM] [--threads 1]

Each program starts a 120 s search (one thread, seed 1, --json --quiet) and gets the signal at
each moment (seconds after its start; one run per moment). The latency is from the signal to the
process's exit, measured here (time.monotonic around os.kill and wait). Each run must exit with
128 + the signal's number and print a JSON line with "interrupted": true and its result (the cut,
the path's log10 F). Prints a markdown table. Run it with nothing else on the cores.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run_once(command, moment, signal_number):
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(moment)
    if process.poll() is not None:
        sys.exit(f"interrupt_latency.py: {' '.join(command)} ended before {moment} s: {process.stderr.read()}")
    sent = time.monotonic()
    os.kill(process.pid, signal_number)
    out, err = process.communicate()
    latency = time.monotonic() - sent
    expected = 128 + signal_number
    if process.returncode != expected:
        sys.exit(f"interrupt_latency.py: exit code {process.returncode}, expected {expected}:\n{out}{err}")
    line = json.loads(out.strip().splitlines()[-1])
    if line.get("interrupted") is not True:
        sys.exit(f"interrupt_latency.py: no \"interrupted\": true in {line}")
    return latency, line


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(HERE, "..", "build-o3"))
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    parser.add_argument("--moments", default="3,7,15,30")
    parser.add_argument("--signal", default="INT", choices=("INT", "TERM"))
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    moments = [float(m) for m in args.moments.split(",")]
    signal_number = signal.SIGINT if args.signal == "INT" else signal.SIGTERM
    common = ["--time-limit", "120", "--seed", "1", "--threads", str(args.threads), "--json", "--quiet"]
    jobs = [
        ("kspin-maxcut", "G81", [os.path.join(args.build, "examples", "kspin-maxcut"),
                                 os.path.join(args.data, "gset", "G81.txt")] + common,
         lambda line: f"cut {line['cut']}"),
        ("kspin-tnco", "m20 (cotengra JSON)", [os.path.join(args.build, "examples", "kspin-tnco"),
                                               os.path.join(args.data, "sycamore", "sycamore_n53_m20_s0_e0_pABCDCDAB.json")]
         + common, lambda line: f"log10 F {line['log10_flops']:.3f}"),
    ]
    print(f"| program | instance | SIG{args.signal} at (s) | latency (ms) | exit code | result written |")
    print("|---|---|---|---|---|---|")
    for program, instance, command, result in jobs:
        latencies = []
        for moment in moments:
            latency, line = run_once(command, moment, signal_number)
            latencies.append(latency)
            print(f"| {program} | {instance} | {moment:g} | {1000 * latency:.1f} | {128 + signal_number} | {result(line)} |",
                  flush=True)
        print(f"| {program} | {instance} | max | {1000 * max(latencies):.1f} | | |", flush=True)


if __name__ == "__main__":
    main()
