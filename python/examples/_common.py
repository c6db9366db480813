# SPDX-License-Identifier: Apache-2.0
"""What the examples share: the command line and opening the bus (real or fake)."""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
import uuid

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import fja  # noqa: E402
from fja.fake import FakeJoint  # noqa: E402


def parser(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--iface", default="can0", help="SocketCAN interface (default can0)")
    p.add_argument("--node", type=int, default=1, help="joint node id 1..63 (default 1)")
    p.add_argument("--fake", action="store_true",
                   help="no hardware: a fake joint (fja.fake) on a python-can virtual bus")
    return p


@contextlib.contextmanager
def open_bus(args, **fake_kwargs):
    """The Bus of the command line; with --fake, a FakeJoint serving args.node beside it."""
    if not args.fake:
        with fja.Bus(args.iface) as bus:
            yield bus, None
        return
    channel = f"fja-example-{uuid.uuid4().hex[:8]}"
    with FakeJoint(channel, node=args.node, **fake_kwargs) as fake:
        with fja.Bus(channel, interface="virtual") as bus:
            yield bus, fake


def run(main) -> None:
    """sys.exit(main()), with a library error as one line on stderr and exit 1."""
    try:
        sys.exit(main())
    except fja.FjaError as e:
        print(f"{os.path.basename(sys.argv[0])}: {e}", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        sys.exit(130)
