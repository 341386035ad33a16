"""Layer 1, the chapter's equations: plain vectorised functions on numpy arrays, by topic.

:mod:`.soil` (pressure-sinkage, shear and friction laws), :mod:`.pressure`
(contact-pressure distributions), :mod:`.contact` (the one stress
integrator), :mod:`.quadrature` (its graded node rules), :mod:`.geometry`
and :mod:`.profiles` (the shapes of the rigid
and flexible contacts), :mod:`.resistance` (compaction and rigid-wheel
sinkage), :mod:`.drive` (friction drive and internal losses),
:mod:`.performance` (drawbar pull, traction coefficient, efficiency).

They import numpy, scipy and :mod:`trackcalc.core` only: nothing here knows
of cases, files, workbooks or widgets.
"""
