command: python -m selros_environments.fit_detector ../shared/data/selros30-dev
fitted_on:
  025m:
  - '21'
  - '22'
  - '23'
  - '24'
  - '25'
  02m:
  - '01'
  - '02'
  - '03'
  - '04'
  - '05'
  - '06'
  - '07'
  - 08
  - 09
  - '10'
dev:
  025m:
    homes: 5.0
    segments_per_home: 7.4
    labels_per_segment: 21.027
    own_share: 0.3072
    neighbour_share: 0.1105
    elsewhere_share: 0.0437
    anywhere_share: 0.3843
    nowhere_share: 0.1542
    home_wide_share: 0.2442
    home_wide_per_home: 8.4
  02m:
    homes: 10.0
    segments_per_home: 5.9
    labels_per_segment: 17.9492
    own_share: 0.2521
    neighbour_share: 0.1284
    elsewhere_share: 0.0227
    anywhere_share: 0.3456
    nowhere_share: 0.2512
    home_wide_share: 0.3264
    home_wide_per_home: 8.6667
generated:
  025m:
    homes: 120.0
    segments_per_home: 5.6167
    labels_per_segment: 20.3858
    own_share: 0.2945
    neighbour_share: 0.0996
    elsewhere_share: 0.0381
    anywhere_share: 0.4074
    nowhere_share: 0.1603
    home_wide_share: 0.2644
    home_wide_per_home: 7.7889
  02m:
    homes: 120.0
    segments_per_home: 5.7083
    labels_per_segment: 17.9241
    own_share: 0.2518
    neighbour_share: 0.1296
    elsewhere_share: 0.0228
    anywhere_share: 0.3443
    nowhere_share: 0.2515
    home_wide_share: 0.3261
    home_wide_per_home: 7.4184
models:
  025m:
    own_rate: 0.6562
    neighbour_rate: 0.1266
    far_rate: 0.09
    home_wide_labels: 0.0
    home_wide_rate: 0.75
    fixtures: 5.3125
    hallucinations: 3.2188
  02m:
    own_rate: 0.4438
    neighbour_rate: 0.1484
    far_rate: 0.0406
    home_wide_labels: 5.875
    home_wide_rate: 0.8531
    fixtures: 0.5938
    hallucinations: 3.875
