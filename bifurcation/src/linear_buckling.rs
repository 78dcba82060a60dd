//! Linearised buckling `(K0 + p KG) x = 0` (in progress).
