#!/usr/bin/env python3
"""Loads bt-core's XML exports in BehaviorTree.CPP 4 (PyPI behaviortreepy) and ticks them.

    cargo run -p bt-core --example export_all -- target/exports
    python3 bt-core/conformance/load_exports.py target/exports/*.xml

Every Action and Condition declared in a file's TreeNodesModel is registered as a dummy
(conditions succeed, actions run once then succeed); anything else must be a BT.CPP
built-in. Fails if BT.CPP refuses a file or throws while ticking it.
"""

import sys
import xml.etree.ElementTree as ET

import behaviortreepy as bt


def load(path):
    root = ET.parse(path).getroot()
    factory = bt.BehaviorTreeFactory()
    for model in root.iter("TreeNodesModel"):
        for node in model:
            nid = node.get("ID")
            if node.tag == "Condition":
                factory.register_simple_condition(nid, lambda n: bt.NodeStatus.SUCCESS)
            elif node.tag == "Action":
                factory.register_simple_stateful_action(
                    nid, lambda n: bt.NodeStatus.RUNNING, lambda n: bt.NodeStatus.SUCCESS)
            else:
                sys.exit(f"{path}: {node.tag} {nid} is not a BT.CPP built-in")
    with open(path) as f:
        tree = factory.create_tree_from_text(f.read())
    statuses = [tree.tick_exactly_once().name for _ in range(5)]
    tree.halt_tree()
    return statuses


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        print(f"{path}: BehaviorTree.CPP loads it, ticks {' '.join(load(path))}")


if __name__ == "__main__":
    main()
