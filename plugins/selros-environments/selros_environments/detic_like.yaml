command: python -m selros_environments.fit_detector ../shared/data/selros30-dev --source
  mixed --houses ../shared/data/procthor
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
    segments_per_home: 7.6667
    labels_per_segment: 20.9641
    own_share: 0.307
    neighbour_share: 0.1077
    elsewhere_share: 0.0447
    anywhere_share: 0.3868
    nowhere_share: 0.1537
    home_wide_share: 0.2445
    home_wide_per_home: 7.0288
  02m:
    homes: 120.0
    segments_per_home: 6.975
    labels_per_segment: 17.9833
    own_share: 0.2512
    neighbour_share: 0.127
    elsewhere_share: 0.0341
    anywhere_share: 0.3372
    nowhere_share: 0.2505
    home_wide_share: 0.3262
    home_wide_per_home: 7.5243
models:
  025m:
    own_rate: 0.6219
    neighbour_rate: 0.147
    far_rate: 0.0419
    home_wide_labels: 2.4375
    home_wide_rate: 0.8187
    fixtures: 4.125
    hallucinations: 3.0
  02m:
    own_rate: 0.3594
    neighbour_rate: 0.1517
    far_rate: 0.0
    home_wide_labels: 7.0
    home_wide_rate: 0.8
    fixtures: 1.0626
    hallucinations: 3.8125
