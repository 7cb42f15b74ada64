"""Write the shipped G1 walking clips and print their check numbers.

python -m mushroom_loco.expert_generation.biped --out mushroom_loco/robots/g1/reference
"""

from __future__ import annotations

import argparse
import json

from mushroom_loco.datasets import save_dataset
from mushroom_loco.utils.command_line import output_file, output_location

from .library import CLIP_PLANS
from .report import clip_report, markdown_table


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=output_location, required=True, help="folder for the <name>.npz clips")
    parser.add_argument("--names", nargs="*", default=None, help=f"subset of {sorted(CLIP_PLANS)}")
    parser.add_argument("--rate", type=float, default=30.0, help="output rate (Hz)")
    parser.add_argument("--json", type=output_file, default=None, help="also write the check numbers here")
    args = parser.parse_args(argv)
    names = args.names or list(CLIP_PLANS)
    rows = []
    for name in names:
        if name not in CLIP_PLANS:
            parser.error(f"unknown clip {name!r}; choose from {sorted(CLIP_PLANS)}")
        row, result = clip_report(name, CLIP_PLANS[name], args.rate)
        path = save_dataset(result.dataset, args.out / f"{name}.npz")
        row["bytes"] = path.stat().st_size
        rows.append(row)
        print(json.dumps(row), flush=True)
    print(markdown_table(rows))
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
