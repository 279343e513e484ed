"""Column groups of the Jacobian of the derivatives from the FMU's declared ModelStructure.

Run from the repository root: .venv/bin/python docs/measurements/jacobian_groups.py
[target/fmu/FibrePendulum.fmu]. Two columns can share a finite-difference evaluation when
no derivative depends on both states; a greedy colouring in the model description's state
order gives the number of right-hand sides a master needs per Jacobian instead of one per
state. The recorded output: docs/measurements/jacobian-groups.md.
"""

import sys

from fmpy import read_model_description

md = read_model_description(sys.argv[1] if len(sys.argv) > 1 else "target/fmu/FibrePendulum.fmu")
states = [d.variable.derivative for d in md.derivatives]
index = {id(v): k for k, v in enumerate(states)}
rows = [{index[id(v)] for v in (d.dependencies or []) if id(v) in index} for d in md.derivatives]
cols = [{r for r, deps in enumerate(rows) if c in deps} for c in range(len(states))]
groups: list[list[int]] = []
for c in range(len(states)):
    for members in groups:
        if all(not (cols[c] & cols[m]) for m in members):
            members.append(c)
            break
    else:
        groups.append([c])
nonzeros = sum(len(r) for r in rows)
print(f"{len(states)} states, {nonzeros} declared non-zeros of the Jacobian, "
      f"{len(groups)} column groups (greedy colouring in state order)")
