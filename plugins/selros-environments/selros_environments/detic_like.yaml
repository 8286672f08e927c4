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
    Bathroom_segments: 7.0
    Bathroom_own_signature: 1.0
    Bathroom_other_signature: 0.5714
    Bedroom_segments: 4.0
    Bedroom_own_signature: 0.75
    Bedroom_other_signature: 1.0
    Kitchen_segments: 8.0
    Kitchen_own_signature: 0.875
    Kitchen_other_signature: 0.75
    LivingRoom_segments: 18.0
    LivingRoom_own_signature: 0.8333
    LivingRoom_other_signature: 0.6667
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
    Bathroom_segments: 9.0
    Bathroom_own_signature: 0.8889
    Bathroom_other_signature: 0.6667
    Bedroom_segments: 17.0
    Bedroom_own_signature: 0.8824
    Bedroom_other_signature: 0.6471
    Kitchen_segments: 15.0
    Kitchen_own_signature: 0.2667
    Kitchen_other_signature: 0.7333
    LivingRoom_segments: 18.0
    LivingRoom_own_signature: 0.9444
    LivingRoom_other_signature: 0.2778
generated:
  025m:
    homes: 120.0
    segments_per_home: 7.6667
    labels_per_segment: 20.9467
    own_share: 0.3055
    neighbour_share: 0.1075
    elsewhere_share: 0.045
    anywhere_share: 0.3877
    nowhere_share: 0.1542
    home_wide_share: 0.244
    home_wide_per_home: 7.0096
    Bathroom_segments: 189.0
    Bathroom_own_signature: 0.9524
    Bathroom_other_signature: 0.582
    Bedroom_segments: 237.0
    Bedroom_own_signature: 0.8228
    Bedroom_other_signature: 0.7679
    Kitchen_segments: 173.0
    Kitchen_own_signature: 0.8208
    Kitchen_other_signature: 0.6936
    LivingRoom_segments: 321.0
    LivingRoom_own_signature: 0.9283
    LivingRoom_other_signature: 0.7072
  02m:
    homes: 120.0
    segments_per_home: 6.975
    labels_per_segment: 17.7145
    own_share: 0.2421
    neighbour_share: 0.126
    elsewhere_share: 0.0293
    anywhere_share: 0.3516
    nowhere_share: 0.251
    home_wide_share: 0.3279
    home_wide_per_home: 7.7282
    Bathroom_segments: 167.0
    Bathroom_own_signature: 0.8503
    Bathroom_other_signature: 0.5329
    Bedroom_segments: 298.0
    Bedroom_own_signature: 0.7886
    Bedroom_other_signature: 0.6711
    Kitchen_segments: 154.0
    Kitchen_own_signature: 0.7792
    Kitchen_other_signature: 0.6039
    LivingRoom_segments: 218.0
    LivingRoom_own_signature: 0.9037
    LivingRoom_other_signature: 0.5459
models:
  025m:
    own_rate: 0.7531
    neighbour_rate: 0.1407
    far_rate: 0.0468
    salience: 0.625
    leak_salience: 0.0
    home_wide_labels: 2.25
    home_wide_rate: 0.8094
    fixtures: 3.625
    hallucinations: 3.0938
  02m:
    own_rate: 0.325
    neighbour_rate: 0.1531
    far_rate: 0.0013
    salience: 1.0
    leak_salience: 0.2188
    home_wide_labels: 7.0625
    home_wide_rate: 0.7656
    fixtures: 1.3125
    hallucinations: 3.75
