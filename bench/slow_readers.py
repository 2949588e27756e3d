#!/usr/bin/env python3
"""Resident memory of a server under readers that never read (docs/RELIABILITY.md).

Starts `atelier serve` (the binary named, default build/cli/atelier) on a loopback port, asks
once for a 2048x2048 watercolor PNG (about 4 MiB, then cached), opens READERS connections with a
4 KiB receive window that ask for it and never read, and prints the server's RSS before and
1.5 s after. Loopback only; it stops the server and exits by itself.

    python3 bench/slow_readers.py [build/cli/atelier] [READERS]
"""
import os
import re
import socket
import subprocess
import sys
import time

binary = sys.argv[1] if len(sys.argv) > 1 else "build/cli/atelier"
readers = int(sys.argv[2]) if len(sys.argv) > 2 else 100
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
port = 18000 + os.getpid() % 1000
server = subprocess.Popen([binary, "serve", "--port", str(port), "--models",
                           os.path.join(root, "samples"), "-q", "--no-warmup"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def rss_mib():
    with open("/proc/%d/status" % server.pid) as status:
        for line in status:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) // 1024
    return -1


try:
    time.sleep(2)
    target = "/api/v1/render?model=knot.obj&style=watercolor&width=2048&height=2048&format=png"
    request = ("GET %s HTTP/1.1\r\nHost: x\r\n\r\n" % target).encode()
    first = socket.create_connection(("127.0.0.1", port), timeout=60)
    first.sendall(request)
    data = b""
    while True:
        chunk = first.recv(1 << 20)
        data += chunk
        length = re.search(rb"Content-Length: (\d+)", data)
        if not chunk or (length and len(data) >= data.find(b"\r\n\r\n") + 4 + int(length.group(1))):
            break
    before = rss_mib()
    held = []
    for _ in range(readers):
        c = socket.socket()
        c.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        c.connect(("127.0.0.1", port))
        c.sendall(request)
        held.append(c)
    time.sleep(1.5)
    print("%s: RSS %d -> %d MiB with %d readers of a %.1f MiB image"
          % (binary, before, rss_mib(), readers, len(data) / 2**20))
finally:
    server.kill()
    server.wait()
