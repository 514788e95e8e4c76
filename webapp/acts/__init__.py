"""The acts people and machines take: who may record what (policy), what the match's now is (clock), and the
console's form turned into an event (console)."""
