#!/usr/bin/env python3
"""Print the table EXP2_SIXTY_FOURTHS of src/laws/elementary.rs: 2^(j/64), j = 0..63, each
rounded to the nearest double (computed with 60 decimal digits; float(Decimal) rounds
correctly), as u64 bit patterns, one per line (rustfmt's layout)."""
import struct
from decimal import Decimal, getcontext

getcontext().prec = 60
LN2 = Decimal(2).ln()


def bits(j: int) -> int:
    value = float((Decimal(j) / 64 * LN2).exp())
    return struct.unpack("<Q", struct.pack("<d", value))[0]


def literal(b: int) -> str:
    return "0x%04x_%04x_%04x_%04x," % (b >> 48, (b >> 32) & 0xFFFF, (b >> 16) & 0xFFFF, b & 0xFFFF)


for j in range(64):
    print("    " + literal(bits(j)))
