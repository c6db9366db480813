# SPDX-License-Identifier: Apache-2.0
"""gdb_remote.py - a small client of QEMU's gdbstub (the GDB remote serial protocol over TCP).

Only what the cost report needs: read and write memory and registers,
breakpoints and watchpoints, continue, single-step.  Packets are
"$<data>#<two hex digits of the byte sum mod 256>", acknowledged by "+";
QEMU 7.2 keeps acknowledgements on.
"""
import socket
import struct
import time


class GdbError(RuntimeError):
    pass


class Remote:
    def __init__(self, port, host="127.0.0.1", timeout=60.0):
        deadline = time.monotonic() + 10.0
        while True:
            try:
                self.s = socket.create_connection((host, port), timeout=timeout)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.05)
        self.s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""
        self.ack = True
        self.cmd("qSupported:swbreak+;hwbreak+")
        # QEMU answers single-register packets (p, P) only once the client
        # has read the target description.
        self.cmd("qXfer:features:read:target.xml:0,ffb")
        self.cmd("?")

    def _read(self, n=1):
        while len(self.buf) < n:
            d = self.s.recv(65536)
            if not d:
                raise GdbError("gdbstub closed the connection")
            self.buf += d
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def _packet(self):
        while True:
            c = self._read()
            if c == b"$":
                break
        data = b""
        while True:
            c = self._read()
            if c == b"#":
                break
            data += c
        self._read(2)  # checksum: TCP already protects the bytes
        if self.ack:
            self.s.sendall(b"+")
        return data.decode("latin-1")

    def send(self, data):
        raw = data.encode("latin-1")
        self.s.sendall(b"$" + raw + b"#%02x" % (sum(raw) & 0xFF))
        if self.ack:
            while self._read() != b"+":
                pass

    def cmd(self, data):
        self.send(data)
        return self._packet()

    def _ok(self, reply, what):
        if reply != "OK":
            raise GdbError("%s: %r" % (what, reply))

    # memory and registers (Cortex-M: r0-r15 are 0-15, xPSR is 25 in QEMU's description)
    def read(self, addr, n):
        r = self.cmd("m%x,%x" % (addr, n))
        if r.startswith("E") and len(r) == 3:
            raise GdbError("read 0x%x: %s" % (addr, r))
        return bytes.fromhex(r)

    def read32(self, addr):
        return struct.unpack("<I", self.read(addr, 4))[0]

    def write(self, addr, data):
        self._ok(self.cmd("M%x,%x:%s" % (addr, len(data), data.hex())), "write 0x%x" % addr)

    def write32(self, addr, v):
        self.write(addr, struct.pack("<I", v & 0xFFFFFFFF))

    def regs(self):
        """r0-r15."""
        return list(struct.unpack("<16I", bytes.fromhex(self.cmd("g")[:128])))

    def reg(self, n):
        return struct.unpack("<I", bytes.fromhex(self.cmd("p%x" % n)))[0]

    def set_reg(self, n, v):
        self._ok(self.cmd("P%x=%s" % (n, struct.pack("<I", v & 0xFFFFFFFF).hex())),
                 "register %d" % n)

    def pc(self):
        return self.reg(15)

    # kind 0: breakpoint, 2: write watchpoint, 3: read watchpoint, 4: access watchpoint
    def insert(self, kind, addr, size=2):
        self._ok(self.cmd("Z%d,%x,%x" % (kind, addr, size)), "Z%d 0x%x" % (kind, addr))

    def remove(self, kind, addr, size=2):
        self._ok(self.cmd("z%d,%x,%x" % (kind, addr, size)), "z%d 0x%x" % (kind, addr))

    def cont(self):
        return self.cmd("c")

    def step(self):
        return self.cmd("s")

    def pc_xpsr_sp(self):
        g = bytes.fromhex(self.cmd("g"))
        r = struct.unpack_from("<17I", g)  # r0-r15, then xPSR (Cortex-M)
        return r[15], r[16], r[13]

    def step_pc_xpsr_sp(self):
        """One instruction: (stop reply, pc, xpsr, sp).  The register read waits
        for the stop: a byte that arrives while the core runs stops it instead."""
        stop = self.cmd("s")
        return (stop,) + self.pc_xpsr_sp()

    def close(self):
        try:
            self.s.close()
        except OSError:
            pass
