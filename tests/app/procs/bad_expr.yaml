procedure:
  name: bad_expr
  duration_s: 1.0
  steps:
    - at_s: 0
      expect:
        - "watchdog == 0 over 0..0.5"
        - "abs(NacAccel_FA) < 2 furlong always"
