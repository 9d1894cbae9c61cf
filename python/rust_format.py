"""Rust's float formatting, so that rows written here are the bytes `strato campaign` writes:
`{}` (shortest round-trip digits, never an exponent), `{:.N}` and `{:.Ne}`."""
import math
from decimal import Decimal


def display(x):
    """Rust `format!("{}", x)` of an f64: 1.0 -> "1", 1e-7 -> "0.0000001", -0.0 -> "-0"."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    # repr() gives the shortest digits that round-trip, as Rust does; only the layout differs.
    text = format(Decimal(repr(float(x))), "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text


def fixed(x, digits):
    """Rust `format!("{:.N}", x)` (both round the exact binary value half to even)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}f}"


def exponent(x, digits):
    """Rust `format!("{:.Ne}", x)`: "1.234e4", "5.000e-3" (no '+', no leading zeros)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    mantissa, exp = f"{x:.{digits}e}".split("e")
    return f"{mantissa}e{int(exp)}"
