# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures: the package from this clone, a fresh virtual channel per test."""
import os
import sys
import uuid

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON_DIR = os.path.dirname(HERE)
REPO = os.path.dirname(PYTHON_DIR)
sys.path.insert(0, PYTHON_DIR)

import fja  # noqa: E402
from fja.fake import FakeJoint  # noqa: E402


@pytest.fixture
def channel():
    """A python-can virtual channel no other test uses."""
    return f"fja-test-{uuid.uuid4().hex}"


@pytest.fixture
def fake(channel):
    with FakeJoint(channel, node=1, grounded=True) as f:
        yield f


@pytest.fixture
def bus(channel):
    with fja.Bus(channel, interface="virtual") as b:
        yield b


@pytest.fixture
def joint(fake, bus):
    j = bus.joint(1)
    j.wait_state(timeout_s=1.0)
    return j


def required_env(name):
    """The path an environment variable names: skip when unset, fail when it is not a file."""
    path = os.environ.get(name)
    if not path:
        pytest.skip(f"{name} is not set (ctest python.unit sets it)")
    assert os.path.exists(path), f"{name}={path} does not exist"
    return path
