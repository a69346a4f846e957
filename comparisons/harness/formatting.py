"""Numbers and cells as a report prints them: to the precision their errors justify, and empty
where a value does not apply (never "nan")."""

import math


def finite(value):
    try:
        return value is not None and math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def value_with_error(value, error=None, digits=4):
    """``value +- error`` with the error to two significant figures and the value to the same
    decimal place; a common power of ten for very large or small numbers ("(9.9 +- 0.7)e35").
    Without a finite positive error: ``digits`` significant figures. Empty for a non-number."""
    if not finite(value):
        return ""
    value = float(value)
    if not (finite(error) and float(error) > 0.0):
        return number(value, digits)
    error = float(error)
    exponent = 0
    magnitude = max(abs(value), error)
    if magnitude >= 1e4 or magnitude < 1e-3:
        exponent = math.floor(math.log10(magnitude))
        value, error = value / 10 ** exponent, error / 10 ** exponent
    decimals = max(0, 1 - math.floor(math.log10(error)))
    text = f"{value:.{decimals}f} ± {error:.{decimals}f}"
    return f"({text})e{exponent}" if exponent else text


def number(value, digits=4):
    """A plain number to ``digits`` significant figures; empty for NaN or None."""
    if not finite(value):
        return ""
    value = float(value)
    if value == 0.0:
        return "0"
    if value.is_integer() and abs(value) < 1e9:
        return str(int(value))
    return f"{value:.{digits}g}"


def cell(text):
    """Text safe inside a markdown table cell (pipes escaped, no line breaks)."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def table(header, rows):
    """A markdown table from a header list and rows of cells."""
    lines = ["| " + " | ".join(cell(h) for h in header) + " |",
             "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def anchor(*parts):
    """An HTML id from words: lower case, letters, digits and '-' only."""
    text = "-".join(str(p) for p in parts).lower()
    out = "".join(c if c.isalnum() else "-" for c in text)
    while "--" in out:
        out = out.replace("--", "-")
    return out.strip("-") or "section"


def bound_text(check):
    """What a judged check was held to, in words, with the bound that applies to its kind (a
    one-sided bound names no expected value): "<= 0.1 fraction", "1 +- 0.01 code"."""
    units = f" {check.units}" if check.units else ""
    if check.kind == "upper_bound":
        return f"<= {check.tolerance:.6g}{units}"
    if check.kind == "lower_bound":
        return f">= {check.tolerance:.6g}{units}"
    if check.kind == "relative":
        return f"{check.expected:.6g}{units} +- {100 * check.tolerance:.3g} %"
    return f"{check.expected:.6g} +- {check.tolerance:.6g}{units}"
