#!/usr/bin/env python3
"""Writes the seed corpus of fuzzStateFile (tests/fuzz/corpus/state): small valid restart files of versions 1
and 2, 2D and 3D, with and without the carried leapfrog rates. An implementation of the layout documented in
libsph/io/StateFile.cpp independent of the C++ one: the unit test ReliabilityFuzz.SeedCorpusIsReadCleanly reads
every file named valid_* successfully, so the two cannot drift apart unnoticed.
Usage: python3 tests/fuzz/make_state_seeds.py [output dir]"""
import os
import struct
import sys


def fnv1a64(data):
    h = 14695981039346656037
    for b in data:
        h ^= b
        h = (h * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def state_file(version, dim, n, carried):
    out = bytearray(b"SPHFOAM\0")
    out += struct.pack("<IIQ", version, dim, n)
    out += struct.pack("<dqd", 0.25, 17, 1.0e-4)  # time, step, deltaT
    out += struct.pack("<iddd", dim, 0.1, 1.0, 0.0)  # dimension, dx, fluidHeight, floorLevel
    out += struct.pack("<3d", -1.0, -1.0, -1.0 if dim == 3 else 0.0)  # domainMin
    out += struct.pack("<3d", 2.0, 2.0, 2.0 if dim == 3 else 0.0)  # domainMax
    values = lambda base: [base + 0.1 * i for i in range(n)]
    for k in range(dim):
        out += struct.pack(f"<{n}d", *values(0.1 * (k + 1)))  # x
    for k in range(dim):
        out += struct.pack(f"<{n}d", *values(-0.5 * k))  # v
    out += struct.pack(f"<{n}d", *values(1000.0))  # rho
    out += struct.pack(f"<{n}d", *values(0.0))  # e
    out += struct.pack(f"<{n}d", *([10.0] * n))  # m
    out += bytes([0 if i + 1 < n else 1 for i in range(n)])  # kind: the last one a boundary particle
    out += struct.pack(f"<{n}q", *range(n))  # id
    if version >= 2:
        out += struct.pack("<I", 1 if carried else 0)
        if carried:
            out += struct.pack("<d", 2.5e-3)  # stableDeltaT
            for k in range(2 * dim):
                out += struct.pack(f"<{n}d", *values(-9.81 * (k == 1)))  # dvdt, xsph
            out += struct.pack(f"<{n}d", *values(0.5))  # drhodt
            out += struct.pack(f"<{n}d", *values(0.0))  # dedt
    out += struct.pack("<Q", fnv1a64(out)) + b"SPHFEND\0"
    return bytes(out)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "state")
    os.makedirs(out, exist_ok=True)
    seeds = {
        "valid_v1_2d_3": state_file(1, 2, 3, False),
        "valid_v1_3d_2": state_file(1, 3, 2, False),
        "valid_v2_2d_0": state_file(2, 2, 0, False),
        "valid_v2_2d_3": state_file(2, 2, 3, False),
        "valid_v2_2d_3_carried": state_file(2, 2, 3, True),
        "valid_v2_3d_2_carried": state_file(2, 3, 2, True),
    }
    for name, data in seeds.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
    print(f"wrote {len(seeds)} seeds to {out}")


if __name__ == "__main__":
    main()
