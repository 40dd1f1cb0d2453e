"""Reference values for crates/analysis/tests/wilcoxon_scipy.rs.

Run with scipy installed: python wilcoxon_refs.py
Prints one Rust `Case` literal per case and zero method (pratt, wilcox,
zsplit): scipy.stats.wilcoxon(x, y, zero_method=...) otherwise at its
defaults, plus W+ and W- from scipy.stats.rankdata (zeros dropped before
ranking for wilcox; ranked, then dropped for pratt; ranked and split
evenly for zsplit).
"""
import numpy as np
import scipy
from scipy.stats import rankdata, wilcoxon

# The cases (x, y); all_zero_* are error cases in Rust and are printed for the record.
CASES = [
    ('small_exact',
     [0.3, 0.6, 0.03, -0.59, -0.15, -0.69, 0.36, 1.64, -0.19, -0.32],
     [0.49, 0.36, 0.11, -0.93, -0.03, 0.7, -1.34, -0.46, -1.9, -1.29]),
    ('positive_skew_exact',
     [-0.84, 0.76, -0.27, 1.27, 1.16, 0.81, -1.52, 0.46, 0.95, 1.11, -0.53, 0.52, 0.02, 0.19, 2.06, 0.19, 0.97, 1.88, 0.42, 0.89],
     [0.02, 0.01, -0.25, 0.02, 0.27, -0.31, 0.17, 0.02, -0.13, 0.4, 0.15, -0.24, 0.01, 0.12, -0.04, 0.14, -0.01, 0.13, 0.29, -0.14]),
    ('negative_skew_exact',
     [0.04, -0.09, 0.03, -0.24, -0.12, -0.04, 0.18, 0.23, -0.26, -0.16, 0.13, -0.4, -0.09, -0.02, 0.25],
     [1.49, 0.47, 0.43, 0.55, 2.32, 0.37, 0.5, 1.15, 0.68, 0.6, -0.31, 0.79, 0.36, 1.97, 1.45]),
    ('large_asymptotic',
     [0.18, 0.87, -0.14, 1.25, 0.19, 0.78, -1.09, 0.55, -1.49, -1.84, -0.1, -0.7, 0.36, 2.44, -0.63, -0.42, 0.41, 0.69, 0.02, -0.01, 0.9, 0.72, -0.83, 0.12, 0.24, -0.85, 0.46, -0.66, 1.17, 0.39, 0.29, -0.39, 0.08, -1.8, -0.93, 0.56, -1.93, 1.05, -1.55, 0.96, -0.65, 0.98, 0.33, -1.34, 1.45, 1.64, 0.13, -0.07, 0.04, -0.78, 1.3, -0.34, 0.15, -0.59, -0.43, -1.08, 1.46, 0.05, 1.17, 0.21],
     [-0.69, -0.33, -0.56, 0.01, -0.38, -0.3, -1.38, -0.81, 1.65, -0.67, -1.05, 0.34, 1.41, -1.45, -0.21, -0.63, -1.76, 0.73, -0.02, 0.07, -0.75, 0.45, -0.54, -0.14, -1.11, -1.22, 1.34, -0.51, 0.29, -0.03, -0.44, -0.51, 0.63, -0.3, -0.15, 0.02, 1.18, 0.68, 0.38, -0.56, -1.38, 0.95, 0.97, -0.14, 0.54, 0.78, 0.83, 0.92, -0.46, 1.51, -1.25, 0.86, 0.49, 0.87, 1.88, 1.48, -1.15, -1.69, 0.82, -1.02]),
    ('ties_asymptotic',
     [1.0, 3.0, 0.0, 4.0, 1.0, 1.0, 3.0, 5.0, 2.0, 4.0, 1.0, 0.0, 4.0, 4.0, 4.0, 5.0, 2.0, 1.0, 3.0, 3.0],
     [1.0, 3.0, 1.0, 3.0, 3.0, 0.0, 2.0, 3.0, 0.0, 3.0, 4.0, 4.0, 3.0, 4.0, 1.0, 1.0, 0.0, 3.0, 1.0, 4.0]),
    ('zeros_small',
     [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0],
     [1.0, 2.5, 1.0, 4.0, 2.0, 7.5, 3.0, 8.0, 4.5, 6.0]),
    ('ties_small',
     [0.5, 1.5, 0.5, 2.0, 1.0, 3.0, 0.5, 2.5],
     [0.0, 1.0, 0.0, 0.5, 0.5, 1.0, 1.0, 0.0]),
    ('all_positive',
     [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5, 10.5, 11.5],
     [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ('zeros_asymptotic',
     [-0.16, -0.1, -0.94, 0.42, -1.15, -1.01, 1.38, -0.81, 1.18, 1.62, 0.36, 0.65, 2.05, -0.1, -0.49, -1.25, 0.14, 1.58, 1.06, -0.84, -0.76, -0.4, 0.39, -0.11, 0.31, 0.4, -0.2, 0.06, 0.31, 0.02],
     [0.89, -0.1, -0.94, 1.17, -1.15, -1.01, 1.83, -0.81, 1.18, 1.77, 0.36, 0.65, 1.9, -0.1, -0.49, -1.7, 0.14, 1.58, 0.31, -0.84, -0.76, -1.45, 0.39, -0.11, -1.04, 0.4, -0.2, -1.59, 0.31, 0.02]),
    ('ties_n13',
     [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0],
     [0.0, 1.0, 1.0, 5.0, 3.0, 8.0, 6.0, 6.0, 7.0, 12.0, 9.0, 9.0, 14.0]),
    ('ties_n14',
     [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0],
     [0.0, 1.0, 1.0, 5.0, 3.0, 8.0, 6.0, 6.0, 7.0, 12.0, 9.0, 9.0, 14.0, 11.0]),
    ('all_zero_small',
     [1.0, 2.0, 3.0],
     [1.0, 2.0, 3.0]),
    ('all_zero_large',
     [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0],
     [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0]),
    ('no_ties_n50',
     [10.0, 8.5, 4.75, 12.75, -5.0, 9.0, 18.5, 10.75, 6.5, 17.5, -2.25, -4.75, 7.5, 7.75, 18.0, -3.0, 14.5, -3.5, 14.75, 8.0, -5.75, 15.25, 6.25, 12.25, 15.75, 6.75, 10.5, -1.5, 8.25, 12.0, -4.25, 7.0, 11.5, 13.0, 0.25, 18.25, -1.25, 9.25, 12.5, 16.5, 17.25, 0.75, 14.0, 2.5, 11.0, 13.75, 8.75, -4.0, 1.75, 9.75],
     [6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0]),
    ('no_ties_n51',
     [9.75, 11.0, 17.5, 10.75, -3.5, 9.0, 3.75, 17.25, 10.0, 16.0, 6.5, 5.75, 12.25, 17.75, 18.0, -5.0, 0.75, 1.5, 13.5, -1.25, 5.0, 13.75, 16.75, 7.25, 4.0, -4.5, 3.25, -2.0, 13.0, -3.25, 6.75, 18.5, 12.0, 12.75, 18.25, 14.5, 18.75, 7.5, -3.0, 11.75, 0.5, 7.75, -2.25, 9.25, 14.75, -0.5, 10.25, 9.5, -4.25, 15.75, 8.5],
     [6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0]),
]
# A thesis-sized case: 25 pairs, two zeros (W+ + W- = 325 - 3 under pratt).
CASES.append(('thesis_n25_two_zeros',
     [0.12, 0.0, 0.05, 0.31, -0.02, 0.0, 0.44, 0.09, 0.17, -0.06, 0.23, 0.38, 0.01, 0.27, -0.11, 0.14, 0.35, 0.08, 0.2, -0.15, 0.29, 0.41, 0.03, 0.19, 0.33],
     [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
METHOD_NAMES = {"pratt": "Pratt", "wilcox": "Wilcox", "zsplit": "Zsplit"}
print(f"// scipy {scipy.__version__}, numpy {np.__version__}")
for zero_method, rust_name in METHOD_NAMES.items():
    for name, x, y in [c for c in CASES if not c[0].startswith("all_zero")]:
        d = np.array(x) - np.array(y)
        nz = d[d != 0]
        if zero_method == "wilcox":
            r = rankdata(np.abs(nz))
            w_plus, w_minus = float(r[nz > 0].sum()), float(r[nz < 0].sum())
        else:
            r = rankdata(np.abs(d))
            w_plus, w_minus = float(r[d > 0].sum()), float(r[d < 0].sum())
            if zero_method == "zsplit":
                half = float(r[d == 0].sum()) / 2
                w_plus, w_minus = w_plus + half, w_minus + half
        res = wilcoxon(x, y, zero_method=zero_method)
        # The method scipy's method="auto" takes (scipy/stats/_wilcoxon.py),
        # confirmed by recomputing the p-value with that method forced.
        ties = len(set(np.abs(nz))) < len(nz)
        kw = dict(zero_method=zero_method)
        if len(d) > 50:
            method, forced = "Normal", wilcoxon(x, y, method="asymptotic", **kw).pvalue
        elif not ties and len(nz) == len(d):
            method, forced = "Exact", wilcoxon(x, y, method="exact", **kw).pvalue
        elif len(d) <= 13:
            method, forced = "Permutation", wilcoxon(x, y, method=scipy.stats.PermutationMethod(), **kw).pvalue
        else:
            method, forced = "Normal", wilcoxon(x, y, method="asymptotic", **kw).pvalue
        assert forced == res.pvalue, (name, zero_method, forced, res.pvalue)
        fmt = lambda v: "[" + ", ".join(repr(float(a)) for a in v) + "]"
        print(f"Case {{ name: {name!r}, zero_method: {rust_name}, x: &{fmt(x)}, y: &{fmt(y)}, "
              f"w_plus: {w_plus!r}, w_minus: {w_minus!r}, statistic: {float(res.statistic)!r}, "
              f"p: {float(res.pvalue)!r}, method: {method} }},".replace("'", '"'))
for name, x, y in [c for c in CASES if c[0].startswith("all_zero")]:
    print(f"// {name}: n = {len(x)}, scipy p = {wilcoxon(x, y).pvalue!r}")
