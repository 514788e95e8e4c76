"""The message requirements of the rule set (Appendix B, Msg-Requirements), each with a verdict and a reason.

- human-readable: printable text with at least one word of letters; the text ends at the first NUL byte, as
  the GameController read it;
- noNumbers: no digits and no English number words, so a number cannot be spelled out;
- size: at most msgMaxBytes bytes of UTF-8;
- interval: at least msgMinInterval seconds since the team's previous message that passed this check.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass

from webapp.society.spec import Society

NUMBER_WORDS = {
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
    "thirty",
    "forty",
    "fifty",
    "sixty",
    "seventy",
    "eighty",
    "ninety",
    "hundred",
    "thousand",
}
WORD = re.compile(r"[^\W\d_]+", re.UNICODE)


@dataclass(frozen=True)
class Check:
    name: str
    verdict: bool
    reason: str

    def as_dict(self) -> dict:
        return {"name": self.name, "verdict": self.verdict, "reason": self.reason}


def cut_at_nul(text: str) -> str:
    return text.split("\x00", 1)[0]


def human_readable(text: str) -> Check:
    bad = [c for c in text if unicodedata.category(c).startswith("C") and c not in " "]
    if bad:
        codes = ", ".join(f"U+{ord(c):04X}" for c in bad[:3])
        return Check("human-readable", False, f"it holds control or binary characters ({codes})")
    if not WORD.search(text):
        return Check("human-readable", False, "it has no word of letters")
    return Check("human-readable", True, "printable text with words")


def no_numbers(text: str) -> Check:
    digits = sorted({c for c in text if c.isdigit()})
    if digits:
        return Check("noNumbers", False, f"it holds the digit{'s' if len(digits) > 1 else ''} {', '.join(digits)}")
    words = sorted({w for w in (m.group(0).lower() for m in WORD.finditer(text)) if _number_word(w)})
    if words:
        return Check("noNumbers", False, f"it spells out a number: {', '.join(words)}")
    return Check("noNumbers", True, "no digits and no number words")


def _number_word(word: str) -> bool:
    # "twentyone", "fiftyfive": a number word may be glued to another.
    if word in NUMBER_WORDS:
        return True
    return any(word.startswith(w) and word[len(w) :] in NUMBER_WORDS for w in NUMBER_WORDS)


def size(text: str, limit: int) -> Check:
    n = len(text.encode("utf-8"))
    if n > limit:
        return Check("size", False, f"it takes {n} bytes of UTF-8; at most {limit} are allowed")
    return Check("size", True, f"{n} of at most {limit} bytes")


def interval(t: float, previous_passed: float | None, minimum: float) -> Check:
    if previous_passed is None:
        return Check("interval", True, "the team's first message")
    gap = t - previous_passed
    if gap < minimum:
        return Check(
            "interval",
            False,
            f"only {gap:.1f} s since the team's previous message at {previous_passed:g} s; "
            f"at least {minimum:g} s must pass",
        )
    return Check("interval", True, f"{gap:.1f} s since the team's previous message")


def check_message(society: Society, text: str, t: float, previous_passed: float | None) -> list[Check]:
    p = society.parameters
    return [
        human_readable(text),
        no_numbers(text),
        size(text, int(p["msgMaxBytes"].value)),
        interval(t, previous_passed, p["msgMinInterval"].seconds),
    ]


def passed(checks: Iterable[Check | dict]) -> bool:
    return all((c.verdict if isinstance(c, Check) else c["verdict"]) for c in checks)


def delivery_delay(society: Society, message_id: int) -> float:
    """The delay before forwarded messages reach the players (SPL 2014: 3-6 s, random). Deterministic per
    message, so a replay shows the same display."""
    lo, hi = society.parameters["msgDelayMin"].seconds, society.parameters["msgDelayMax"].seconds
    if hi <= lo:
        return lo
    fraction = ((message_id * 2654435761) % 2**32) / 2**32
    return round(lo + (hi - lo) * fraction, 2)
