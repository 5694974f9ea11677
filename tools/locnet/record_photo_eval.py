#!/usr/bin/python3
"""Records a real-photograph test set's score in the model card:
    tools/locnet/record_photo_eval.py CARD BACKDROP SEED EVAL_JSON
EVAL_JSON is `anv1 locnet eval`'s result line on a make_photo_set.py folder (--backdrop BACKDROP --seed
SEED); the card gets metrics.real_photographs[BACKDROP] = accuracy, "none" recall, the confusion matrix
(rows true), the set's size and seed. The card's other fields are kept as they are."""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import locnet_model as lm  # noqa: E402


def main():
    card_path, backdrop, seed, eval_path = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    card = json.loads(pathlib.Path(card_path).read_text())
    r = json.loads(pathlib.Path(eval_path).read_text())
    if r["model"]["sha256"] != card["sha256"]:
        raise SystemExit(f"record_photo_eval: {eval_path} scored another model ({r['model']['sha256'][:8]})")
    card["metrics"].setdefault("real_photographs", {})[backdrop] = {
        "accuracy": r["accuracy"], "none_recall": r["per_class_accuracy"]["none"], "size": r["total"],
        "seed": seed, "confusion": r["confusion"],
        "recipe": f"tools/locnet/make_photo_set.py --backdrop {backdrop} --seed {seed} --count {r['total']}"}
    lm.write_card(pathlib.Path(card_path), card)


if __name__ == "__main__":
    main()
