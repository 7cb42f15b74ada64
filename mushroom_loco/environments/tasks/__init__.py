"""Robot tasks: the A1 (the thesis), the Go2 (APEX) and the G1 (MAP), each a registered class whose
``pieces`` classmethod returns the ``WorldPieces`` its options describe, with the pieces only that
task uses (the A1's reference tracking, the G1's wrist forces and steering)."""
