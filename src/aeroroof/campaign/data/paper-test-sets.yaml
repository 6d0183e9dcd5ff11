# The paper's experiment design (see shared/paper/README.md): slopes 0/15/30/45 deg, calm
# and windy air, both gain sets, a first test and a bias-corrected second test per condition,
# repeated flights per test. 4 x 2 x 2 conditions x 2 tests x 3 repetitions = 96 flights.
name: paper-test-sets
description: slopes 0-45 deg, calm/windy, set1/set2, first and bias-corrected second tests
matrix:
  slope_deg: [0, 15, 30, 45]
  gains: [set1, set2]
  wind: [calm, windy]
repetitions: 3
procedure: bias_corrected
iterations: 2
