# Damper stroke inside its end stops in the 50-year wave (docs/testing-firmware.md). The
# turbine's 20 t tuned mass at Den Hartog's optimum with the hybrid law of
# config/experiments/ctl_hmd.yaml (its stroke protection and stroke-aware gain); the end
# stops are at turbine.damper.stroke_m = 2 m. The wave is a stand-in for the site's
# 50-year extreme wave that a firmware team replaces with its own: a regular wave of
# H 18 m, T 14 s (an assumed H_max = 1.86 x H_s for an H_s of about 10 m; not from the
# IEA 22-MW reference documents), with the constant thrust of config/default.yaml, from
# the static equilibrium. The controller, with its stroke protection set for the extreme
# sea (ctl_set below: protection from 1.0 m, no outward force beyond 1.5 m, the feedback
# backing off from 0.8 m), must keep the stroke off the stops (20 s, more than a wave period: 1.42 m at most with the
# halved gains of ctl_hmd.yaml, 1.56 m with the 1e4 gains, reached before 20 s and not
# exceeded in 40 s; 1.73 m with the absorber and law tuned to the point-mass plant before
# issue 15's retune). With the
# protection of ctl_hmd.yaml as it is (1.4 / 1.8 m) the mass reached 1.98 m, with none it
# hit the stops at 9.9 s (before the retune; with none, now at 10.5 s: actions_fail.yaml). At T 12 s and H 15 m or more the stops are reached with
# either setting (the 3e4 N actuator cannot hold the 20 t mass): a limit of this damper.
procedure:
  name: stroke_50yr_wave
  duration_s: 20.0
  controller_config: ../experiments/ctl_hmd.yaml
  set: ["simulation.initial.start=static", "turbine.damper.enabled=true",
        "turbine.damper.stiffness_Npm=13636", "turbine.damper.damping_Nspm=2026",
        "waves.height_m=18", "waves.period_s=14"]
  ctl_set: ["ctl.damper.stroke_soft_m=1.0", "ctl.damper.stroke_max_m=1.5",
            "ctl.damper.gain_stroke_start_m=0.8", "ctl.damper.gain_stroke_zero_m=1.2"]
  steps:
    - at_s: 0
      expect:
        - "max(abs(damper_stroke_fa_m)) < 2 m always"
        - "max(abs(DamperPos_Stroke_FA)) < 2 m always"
