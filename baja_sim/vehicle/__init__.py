"""The 12-DOF Baja model: equations, numba kernels, fixed-step integrator, batch runner.

Model (see :mod:`baja_sim.vehicle.kernel` for the equations, :mod:`.model` for the statics)
-----------------------------------------------------------------
Degrees of freedom (12): sprung body 6 (CoM position in odom, ZYX Euler angles roll,
pitch, yaw; body-frame velocity and angular velocity), four wheel travels, two front wheel
spins. Each wheel centre moves on its double wishbones' kinematics, chosen by
``suspension.kinematics_model``: 'swing_arm' (the default, calibrated) the equivalent swing
arm (roll-centre height and camber gain per axle, so track and camber change with travel;
with both zero it slides along the body z axis, the prismatic special case: roll centre on
the ground, no track or camber change), or 'hard_points' the wishbones' pivot and ball-joint
points, tie rods and damper mounts (``hard_points_front`` / ``hard_points_rear``,
:mod:`baja_sim.vehicle.hardpoints`): wheel path, camber, bump steer and the unit's and MR
damper's installation ratios follow from the points, solved once per geometry and tabulated
over the travel (65 knots, linear interpolation in the kernel); the MR damper's 73 mm stroke
then ends in stops. :mod:`baja_sim.vehicle.buildable` says whether a parameter set is a car
that could be built (one line per violated limit). The rear wheels share one axle (no
differential, seed Ch. 4.1): its speed is prescribed (``drive.mode`` 'prescribed_speed', the
seed's input) or it is driven by a torque source limited by the engine's power and the
driveline's torque behind the driver's PI speed controller ('torque'; states 23-24), its
drive force and power reported in the run summaries.
Equations from Kane's method with the generalised speeds [v_body(3), omega_body(3),
travel_rate(4)]: an exact 10x10 mass matrix, so energy is conserved when damping is
removed; the front wheel spins are driven by the contact force's moment about the axle
(not passed to the body as well).

Suspension per corner: the gas spring unit (polytropic column, seed eq. 57-58, rebound
stop, bump stop) and the passive hydraulic damper (curve per axle x ``c_fac``) act along
the unit axis, the MR damper along its own inclined axis; each axis has an installation
ratio (lever ratio x cos(inclination) at static, optionally linear in travel): stroke
rate = ratio x wheel travel rate, wheel force = ratio x axial force. Tyres: PAC89
(baja_sim.tyre) with vertical stiffness/damping from the .tir (damping ramped in over the
first millimetres of deflection, never tensile), rolling resistance (a moment on the front
wheels), zero-slip offsets faded out at standstill, lift-off (no force off the ground).
Steering: rack displacement -> road-wheel angles by a steering-arm ratio with
Ackermann correction (config ``steering``).

Closed-loop hook (the API the control layer plugs into)
-------------------------------------------------------
::

    from baja_sim.vehicle import simulate
    trace = simulate(scenario, params, controller=None, plant="ideal")

``scenario`` is a :class:`baja_sim.maneuvers.Scenario` (road, speed program, steering
program, duration, output rate, seed); ``params`` a
:class:`baja_sim.vehicle_params.VehicleParams`. It returns a
:class:`baja_sim.state.VehicleTrace` sampled at ``scenario.output_rate_hz``.

``controller`` is any object with

- ``period_s: float`` -- sampling period (e.g. 0.01 for the seed's 100 Hz);
- optional ``latency_s: float`` -- delay from sampling to the command taking effect;
  default: one period (the command computed from the sample at t_k acts on
  [t_k + latency, t_{k+1} + latency)); 0 is allowed;
- the sample handed to ``step`` at t_k is the trace's row at t_k: its accelerations and
  forces are those under the command in force from t_k on (the one due at t_k). A
  zero-latency command acts only after the sample it was computed from, so with
  ``latency_s`` = 0 the sample shows the previous command; a controller that holds its
  own latency should declare at least one step (see baja_sim.closed_loop);
- ``step(sample: dict[str, np.ndarray]) -> array-like of shape (4,)`` -- called at
  t = 0, period, 2 period, ... with a snapshot of the TRUE state: the same keys and
  units as one sample of :class:`~baja_sim.state.VehicleTrace`
  (``VehicleTrace.sample(i)``: ``time_s``, ``velocity_body_mps``, ``euler_rad``,
  ``angular_velocity_body_radps``, ``accel_body_mps2``, ``wheel_vertical_velocity_mps``,
  ``damper_stroke_m``, ``damper_velocity_mps``, ``mr_damper_force_n``, ...) plus
  ``body_vertical_velocity_corner_mps`` (4,), the world-vertical velocity of the body
  above each wheel [m/s], the skyhook input. Return the per-corner command in order
  [FL, FR, RL, RR];
- optional ``reset()`` -- called once before the run.

Until the first command takes effect the command is the plant's "off" value (0 N / 0 A).

``plant`` says what the command means:

- ``"ideal"``: command = MR damper axial force [N], tension positive (resists extension),
  delivered exactly (zero-order hold), no saturation: the seed's "ideal forces" of
  Ch. 5.2.2 / 5.3.3.1. With no controller the MR force is zero (the seed's passive
  baseline has no MR damper).
- ``"bouc_wen"``: command = coil current [A], clipped to [0, mr_damper.max_current_a];
  the coil current follows it with a first-order lag (``mr_plant.current_time_constant_s``)
  and the force is the current-interpolated Bouc-Wen model of
  :mod:`baja_control.damper.kernels` (its hysteresis state integrated with the vehicle).
  With no controller the current is 0 A: the passive 0 A MR force.

Trace fields (VehicleTrace conventions of baja_sim.state) as this model fills them:
``damper_stroke_m`` / ``damper_velocity_mps`` / ``mr_damper_force_n`` are the MR damper's
(the string pots sat at the MR damper positions, seed Table 4-2); ``spring_force_n`` and
``passive_damper_force_n`` are the spring-damper unit's axial forces; ``wheel_travel_m``
is along the body z axis relative to the static design position; ``road_height_m`` is the
effective road height under each wheel (the road's contact model: tandem cam or rigid disc,
:mod:`baja_sim.road.contact`); ``accel_body_mps2`` is the kinematic CoM
acceleration in base_link (gravity not included); rear ``wheel_spin_radps`` is the
prescribed axle spin.

Converting the seed's vertical control forces to the inclined MR axis (eq. 59 and Ch. 5.1):
the installation ratios are ``params.installation.ratios()`` -> (unit front, unit rear, MR
front, MR rear): MR axial force = vertical wheel force / MR ratio; MR stroke velocity =
-ratio x wheel travel rate (the sample's ``damper_velocity_mps`` already is the MR stroke
velocity, extension positive).

``simulate_batch(scenario, params_list)`` runs many parameter sets (e.g. a c_fac sweep)
without a controller, in parallel over runs in one compiled kernel, and returns a list of
traces. Everything is deterministic: the only randomness is the road, seeded by
``scenario.seed``.

Known limits
------------
- Wheel guidance in the transverse plane only: the wishbone pivot axes are parallel to x
  (no anti-dive/squat, pitch centres at ground level), the wheel centre's small fore-aft
  motion is neglected, bump steer turns the tyre's heading but the rotation is not a
  degree of freedom; unsprung masses are point masses (no wheel-carrier rotary inertia,
  no gyroscopic spin coupling).
- Wheelbase, hard points, unsprung masses, damper curves and the steering ratio are
  assumptions or calibrations (config/vehicle.yaml says which).
- Tyres: PAC89 slip, steady state or lagged by first-order relaxation
  (``tyre.relaxation``; the lateral tyre compliance enters only through the lag), point
  contact under the wheel centre on the effective road of the profile's contact model
  (tandem cam by default: one profile per track for both axles, cams sized by the mean
  static load; the kernel's slope is d(height)/ds, not the cams' own effective slope); road tracks are
  chosen by side (left/right wheels), the road is indexed by world X (straight roads).
- Slip uses a speed floor (``integration.slip_speed_floor_mps``): not valid near standstill.
- The driver (path follower) is a pure-pursuit geometric controller, not the seed's
  Botha-Els driver. No aerodynamics, no brakes; the torque drive is a static engine map
  (torque and power limits, no CVT shift dynamics, no engine braking). Driver motion is not
  modelled (rigid sprung mass, seed Ch. 4.2.1).
"""

from __future__ import annotations

__all__ = ["simulate", "simulate_batch", "Controller"]


def __getattr__(name: str):  # lazy: importing the package must not compile numba kernels
    if name in ("simulate", "simulate_batch", "Controller"):
        from baja_sim.vehicle import runner

        return getattr(runner, name)
    raise AttributeError(name)
