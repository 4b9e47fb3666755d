# The smallest problem file: a name and a design (the article's Table 2), enough
# for simulate, sweep and cam; every other section takes its default.
name: minimal
design: {r0: 1.7, r1: 1.2, r3: 1.9, d: 10.15, L: 34.7}   # mm
