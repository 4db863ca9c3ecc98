# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The one parameter schema: every entry's name, unit, range and default, and the rules.

``entries`` lists the entries (the model inputs and the band's ``uncertainty.*``),
``specs`` the kinds of entry, ``fields`` the values of a set, ``rules`` and
``uncertainty_rules`` the rules across entries, ``parameters`` the validated
``Parameters``; ``numbers`` is the package's one rule for a number. The bottom of the
physics but for ``shape``: it imports no other part of it.
"""
