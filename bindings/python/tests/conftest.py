"""Shared by the tests: the repository root, the pinned Rust reference values, and
floats compared by their bits."""

import json
import pathlib
import struct

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
REFERENCE = pathlib.Path(__file__).with_name("reference.json")


def bits(x):
    """The hex of a float's IEEE-754 bits, as examples/python_reference.rs writes it."""
    return f"{struct.unpack('<Q', struct.pack('<d', float(x)))[0]:016x}"


def all_bits(a):
    return [f"{u:016x}" for u in np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)]


@pytest.fixture(scope="module")
def reference():
    """The Rust API's values (examples/python_reference.rs; tests/python_reference.rs
    checks that the pinned file is its output)."""
    return json.loads(REFERENCE.read_text())
