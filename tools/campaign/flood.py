#!/usr/bin/env python3
"""LCM flood on GLIDER_COMMAND from another process (the campaign's `lcm_flood` kind, issue 13).

  flood.py URL RATE_HZ       (runs until SIGTERM; prints the number of messages sent)

A sender on the vehicle's network with no key: well-formed command_t messages signed with a
random key (each a different counter and a current time, so only the MAC gives them away),
messages of another LCM type, and random bytes, in turn, paced to RATE_HZ. The generated Python
types must be on sys.path (build/gen/python).
"""
import os
import random
import signal
import sys
import time

import lcm
from glider_msgs import command_t, tick_inputs_t


def main():
    url, rate = sys.argv[1], float(sys.argv[2])
    lc = lcm.LCM(url)
    rng = random.Random(int.from_bytes(os.urandom(8), "little"))
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    junk = tick_inputs_t().encode()
    sent = 0
    t0 = time.monotonic()
    while not stop:
        kind = sent % 3
        if kind == 0:
            m = command_t()
            m.utime = int(time.time() * 1e6)
            m.counter = 1_000_000 + sent
            m.command = rng.randint(0, 8)
            m.mac = bytes(rng.getrandbits(8) for _ in range(32))
            data = m.encode()
        elif kind == 1:
            data = junk
        else:
            data = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 200)))
        lc.publish("GLIDER_COMMAND", data)
        sent += 1
        # Paced: ahead of the schedule, sleep; behind it (a busy host), send as fast as we can.
        ahead = sent / rate - (time.monotonic() - t0)
        if ahead > 0.001:
            time.sleep(ahead)
    print(sent, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
