"""A DNS responder on loopback UDP (stdlib only) standing in for the cluster DNS in front of a
headless Service: SRV records for `_http._tcp.SERVICE` with the targets' A records in the
additional section (as CoreDNS answers), and A queries for each target. It lets the fleet test
run HAProxy's `resolvers` + `server-template` exactly as they are configured in the cluster.

    dns = DnsResponder("atelier-headless.fleet.test")
    dns.set({"a1": ("127.0.0.1", 8081), ...})   # the published endpoints, changed at will
    dns.port                                     # where HAProxy's nameserver points
"""
import socket
import struct
import threading

TYPE_A, TYPE_AAAA, TYPE_SRV, CLASS_IN = 1, 28, 33, 1
NOERROR, FORMERR, NXDOMAIN = 0, 1, 3


def encode_name(name):
    out = b""
    for label in name.rstrip(".").split("."):
        out += bytes([len(label)]) + label.encode()
    return out + b"\0"


def decode_name(packet, offset):
    """(name, offset after it); queries carry no compression pointers but a check is cheap."""
    labels = []
    while True:
        length = packet[offset]
        if length & 0xC0:
            raise ValueError("compressed name in a question")
        offset += 1
        if length == 0:
            return ".".join(labels).lower(), offset
        labels.append(packet[offset:offset + length].decode("ascii", "replace"))
        offset += length


class DnsResponder:
    def __init__(self, service, ttl=1):
        self.service, self.ttl = service.lower().rstrip("."), ttl
        self.srv_name = f"_http._tcp.{self.service}"
        self.endpoints, self.lock = {}, threading.Lock()
        self.queries = {}  # (name, type) -> count, to show that HAProxy really asked
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.stopping = False
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def set(self, endpoints):
        """endpoints: name -> (ipv4, port); the target of each is NAME.SERVICE."""
        with self.lock:
            self.endpoints = dict(endpoints)

    def target(self, name):
        return f"{name}.{self.service}"

    def record(self, name, rtype, rdata):
        return encode_name(name) + struct.pack(">HHIH", rtype, CLASS_IN, self.ttl, len(rdata)) + rdata

    def answer(self, query):
        qid, flags, qdcount = struct.unpack(">HHH", query[:6])
        if qdcount != 1:
            return struct.pack(">HHHHHH", qid, 0x8000 | FORMERR, 0, 0, 0, 0)
        qname, end = decode_name(query, 12)
        qtype, _ = struct.unpack(">HH", query[end:end + 4])
        question = query[12:end + 4]
        with self.lock:
            self.queries[(qname, qtype)] = self.queries.get((qname, qtype), 0) + 1
            endpoints = dict(self.endpoints)
        targets = {self.target(n): addr for n, addr in endpoints.items()}
        answers, additional, rcode = [], [], NOERROR
        if qname == self.srv_name:
            if qtype == TYPE_SRV:
                weight = 100 // max(1, len(targets))  # as CoreDNS: 100 shared by the records
                for t, (ip, port) in sorted(targets.items()):
                    answers.append(self.record(qname, TYPE_SRV, struct.pack(">HHH", 0, weight, port) + encode_name(t)))
                    additional.append(self.record(t, TYPE_A, socket.inet_aton(ip)))
        elif qname in targets:
            if qtype == TYPE_A:
                answers.append(self.record(qname, TYPE_A, socket.inet_aton(targets[qname][0])))
        elif qname != self.service:
            rcode = NXDOMAIN  # a name we do not know (a pod gone): as the cluster DNS says
        # QR, AA, RD copied, RA; an EDNS OPT in the query is ignored (the answer fits in 512 bytes).
        header = struct.pack(">HHHHHH", qid, 0x8400 | (flags & 0x0100) | 0x0080 | rcode, 1,
                             len(answers), 0, len(additional))
        return header + question + b"".join(answers) + b"".join(additional)

    def serve(self):
        while not self.stopping:
            try:
                query, peer = self.sock.recvfrom(4096)
            except OSError:
                return
            try:
                self.sock.sendto(self.answer(query), peer)
            except (ValueError, struct.error, IndexError):
                pass  # malformed: no answer, as a real server might

    def asked(self, qtype):
        with self.lock:
            return sum(n for (name, t), n in self.queries.items() if t == qtype)

    def close(self):
        self.stopping = True
        self.sock.close()
