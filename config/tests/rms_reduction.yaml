# The nacelle-acceleration RMS reduction the controller claims at the design case
# (docs/testing-firmware.md): the paper's regular wave (H 4 m, T 12 s) with the constant
# thrust of config/default.yaml, from the static equilibrium, the turbine's 20 t tuned
# mass at Den Hartog's optimum (config/experiments/demo.yaml) driven by the hybrid law of
# config/experiments/ctl_hmd.yaml. The claim: at least 25 % less fore-aft nacelle
# acceleration RMS over 10..60 s than with the damper off. The first procedure measures
# the baseline (0.0817 m/s^2 on this model; it fails when the plant changes so that the
# number below no longer holds), the second checks the claim against it.
procedures:
  - name: rms_baseline_damper_off
    duration_s: 60.0
    set: ["simulation.initial.start=static", "turbine.damper.enabled=false"]
    ctl_set: ["ctl.damper.mode=off"]
    steps:
      - at_s: 0
        expect:
          - "rms(nacelle_accel_fa_mps2) > 0.080 at end of 10..60"
          - "rms(nacelle_accel_fa_mps2) < 0.083 at end of 10..60"
  - name: rms_reduction_active
    duration_s: 60.0
    controller_config: ../experiments/ctl_hmd.yaml
    set: ["simulation.initial.start=static", "turbine.damper.enabled=true",
          "turbine.damper.stiffness_Npm=13636", "turbine.damper.damping_Nspm=2026"]
    steps:
      - at_s: 0
        expect:
          - "rms(nacelle_accel_fa_mps2) < (1 - 0.25) * 0.0817 at end of 10..60"
          - "DamperState_Mode == Force over 0.1..60"
