// The firmware twin in the browser: coursekit.sim.twin.run, tick for tick, in JavaScript.
//
// One ES module, no imports, no library. run(config) takes the JSON that
// coursekit.views.twin_web.config() writes and returns the per-tick records of
// coursekit.views.twin_web.reference() (the Python run's). Every tick is one pass of the
// firmware's loop() (5 ms): the IMU's 16-bit reading, the firmware mirror (complementary
// filter, engage and stop angles, the listing's cascade or a course balance law, the
// +-300 clamp, MAX_ACCEL, the timer periods), whole STEP pulses, the body's Runge-Kutta step.
//
// The arithmetic is the Python mirror's, operation for operation and in the same order
// (JavaScript numbers are IEEE doubles, as Python's floats; neither fuses a multiply and
// an add). Where the mirror uses 32-bit floats (the set-point ramps, numpy.float32) this
// module rounds with Math.fround. Python's round() rounds half to even (roundHalfEven);
// Python's min and max return the first argument on a tie (pyMin, pyMax). What can still
// differ is the last bit of Math.sin, Math.cos and Math.atan2 (V8's fdlibm against the C
// library's), which the tests bound. No published number is written here: the config
// carries them (config.constants, config.body, config.imu).
//
// config: { scenario: {duration s, initial_tilt deg, initial_rate deg/s, push: null | {start, duration s,
//   force N}, commands: [[t s, char]], angle_ramp: null | [inc, dec, limit], continue_after_fall},
//   hardware: {microstep 1|2|4|8|16, wiring_sign +-1, loop_period s}, options: FirmwareOptions' fields,
//   law: null (the listing's cascade of dPIDs) | {type: "pid", kp, ki, kd, tau, sample_time, reference,
//   units} | {type: "cascade", inner: <pid>, outer_kp, outer_ki, radius, tilt_limit, speed_filter,
//   speed_reference} | {type: "state-feedback", A, B, C, K, L, sample_time, reference, speed_reference,
//   units}, body: Body's coefficients with R and g, imu: scale factors, filter weights, bias, noise
//   (with draws, or a seed), constants: the firmware's }. A law's units ({microstep, wiring_sign})
//   default to the hardware's. checkConfig(config) throws an Error naming the first bad parameter.
// run(config) returns per-tick arrays (t, tilt, rate, estimate, target, command, motor_speed,
//   step_rate, wheel_rate, x, balancing, accel, push_force, tilt_acc, imu_raw, steps; pairs for the two
//   motors, triples ay, az, gx for the IMU), fell, n (ticks), engage_time and stop_time (s, the start
//   of the first tick that ends balancing and of the first after it that ends stopped; null if none).

export const LAW_TYPES = ["pid", "cascade", "state-feedback"];
const MICROSTEPS = [1, 2, 4, 8, 16];
const COMMANDS = "IiJjKkXxYyZzOoHETfbtlrSUR";
const LONG_MAX = 2147483647;

// ---------------------------------------------------------------- small helpers (Python's semantics)

function pyMax(a, b) { return b > a ? b : a; }
function pyMin(a, b) { return b < a ? b : a; }
function clamp(x, lo, hi) { return pyMin(pyMax(x, lo), hi); }

/** Python's round(): to the nearest integer, a half to the even one. */
export function roundHalfEven(x) {
  let r = Math.round(x);                 // a half goes up
  if (r - x === 0.5 && r % 2 !== 0) r -= 1;
  return r;
}

/** coursekit.sim.imu.int16: round, then saturate at the 16-bit range. */
function int16(v) {
  if (Number.isNaN(v)) throw new Error("twin: the IMU's reading is not a number (the run diverged)");
  const q = roundHalfEven(v);
  return q > 32767 ? 32767 : (q < -32768 ? -32768 : q);
}

// ---------------------------------------------------------------- checks of the config

function fail(name, must, got) {
  throw new Error(`twin: ${name} must be ${must}, got ${JSON.stringify(got) ?? String(got)}`);
}
function num(name, v) { if (typeof v !== "number" || !Number.isFinite(v)) fail(name, "a finite number", v); return v; }
function pos(name, v) { if (num(name, v) <= 0) fail(name, "> 0", v); return v; }
function nonneg(name, v) { if (num(name, v) < 0) fail(name, ">= 0", v); return v; }
function bool(name, v) { if (typeof v !== "boolean") fail(name, "true or false", v); return v; }
function obj(name, v) { if (v === null || typeof v !== "object" || Array.isArray(v)) fail(name, "an object", v); return v; }
function nums(name, v, len) {
  if (!Array.isArray(v) || (len !== undefined && v.length !== len)) fail(name, `a list of ${len ?? "some"} numbers`, v);
  v.forEach((x, i) => num(`${name}[${i}]`, x));
  return v;
}
function matrix(name, v, rows, cols) {
  if (!Array.isArray(v) || v.length !== rows) fail(name, `a ${rows} x ${cols} matrix`, v);
  v.forEach((row, i) => nums(`${name}[${i}]`, row, cols));
  return v;
}
function units(name, u, hardware) {
  if (u === undefined || u === null) return { microstep: hardware.microstep, wiring_sign: hardware.wiring_sign };
  obj(name, u);
  if (!Number.isInteger(u.microstep) || u.microstep < 1) fail(`${name}.microstep`, "an integer >= 1", u.microstep);
  if (u.wiring_sign !== 1 && u.wiring_sign !== -1) fail(`${name}.wiring_sign`, "1 or -1", u.wiring_sign);
  return u;
}
function checkPid(name, law, hardware) {
  for (const k of ["kp", "ki", "kd"]) num(`${name}.${k}`, law[k]);
  if (law.reference !== undefined) num(`${name}.reference`, law.reference);
  pos(`${name}.tau`, law.tau);
  pos(`${name}.sample_time`, law.sample_time);
  units(`${name}.units`, law.units, hardware);
}

/** Check config as run() takes it; throws an Error naming the first bad parameter. Returns config. */
export function checkConfig(config) {
  obj("config", config);
  const s = obj("scenario", config.scenario), h = obj("hardware", config.hardware);
  const o = obj("options", config.options), c = obj("constants", config.constants);
  for (const k of ["speed_limit", "max_accel", "angle_limit", "timer_hz", "timer_max", "pulses_per_unit",
    "gyro_scale", "full_steps", "fallen"]) pos(`constants.${k}`, c[k]);
  nums("constants.speed_filter", c.speed_filter, 2);
  for (const k of ["speed_ramp", "steer_ramp", "angle_ramp"]) nums(`constants.${k}`, c[k], 3);
  nums("constants.serial_steps", c.serial_steps, 7);
  pos("scenario.duration", s.duration);
  num("scenario.initial_tilt", s.initial_tilt);
  if (Math.abs(s.initial_tilt) >= c.fallen) fail("scenario.initial_tilt", `within +-${c.fallen} degrees`, s.initial_tilt);
  num("scenario.initial_rate", s.initial_rate);
  if (s.push !== null && s.push !== undefined) {
    obj("scenario.push", s.push);
    nonneg("scenario.push.start", s.push.start);
    pos("scenario.push.duration", s.push.duration);
    num("scenario.push.force", s.push.force);
    if (s.push.start + s.push.duration > s.duration)
      fail("scenario.push", `to end within the run (${s.duration} s)`, s.push);
  }
  if (s.commands !== undefined) {
    if (!Array.isArray(s.commands)) fail("scenario.commands", "a list of [time, character]", s.commands);
    s.commands.forEach((tc, i) => {
      if (!Array.isArray(tc) || tc.length !== 2) fail(`scenario.commands[${i}]`, "[time, character]", tc);
      nonneg(`scenario.commands[${i}][0]`, tc[0]);
      if (typeof tc[1] !== "string" || tc[1].length !== 1 || !COMMANDS.includes(tc[1]))
        fail(`scenario.commands[${i}][1]`, `one of serialData's characters (${COMMANDS})`, tc[1]);
    });
  }
  if (s.angle_ramp !== null && s.angle_ramp !== undefined) {
    nums("scenario.angle_ramp", s.angle_ramp, 3).forEach((v, i) => pos(`scenario.angle_ramp[${i}]`, v));
  }
  if (!MICROSTEPS.includes(h.microstep)) fail("hardware.microstep", `one of ${MICROSTEPS.join(", ")}`, h.microstep);
  if (h.wiring_sign !== 1 && h.wiring_sign !== -1) fail("hardware.wiring_sign", "1 or -1", h.wiring_sign);
  pos("hardware.loop_period", h.loop_period);
  if (roundHalfEven(s.duration / h.loop_period) < 1)
    fail("scenario.duration", `at least one loop period (${h.loop_period} s)`, s.duration);
  nums("options.stability_gains", o.stability_gains, 3);
  nums("options.speed_gains", o.speed_gains, 3);
  for (const k of ["ta_as_printed", "speed_status", "exact_timer"]) bool(`options.${k}`, o[k]);
  if (o.motor1_direction !== "tspeed" && o.motor1_direction !== "speedMotor1")
    fail("options.motor1_direction", "'tspeed' or 'speedMotor1'", o.motor1_direction);
  pos("options.engage_angle", o.engage_angle);
  pos("options.stop_angle", o.stop_angle);
  if (o.stop_angle <= o.engage_angle) fail("options.stop_angle", `> engage_angle (${o.engage_angle})`, o.stop_angle);
  const law = config.law;
  if (law !== null && law !== undefined) {
    obj("law", law);
    if (!LAW_TYPES.includes(law.type))
      fail("law.type", `one of ${LAW_TYPES.map((t) => `'${t}'`).join(", ")} (or law null: the listing's cascade)`, law.type);
    if (law.type === "pid") checkPid("law", law, h);
    if (law.type === "cascade") {
      checkPid("law.inner", obj("law.inner", law.inner), h);
      for (const k of ["outer_kp", "outer_ki", "speed_reference"]) num(`law.${k}`, law[k] ?? 0);
      for (const k of ["radius", "tilt_limit", "speed_filter"]) pos(`law.${k}`, law[k]);
    }
    if (law.type === "state-feedback") {
      const n = Array.isArray(law.A) ? law.A.length : 0;
      if (n !== 4) fail("law.A", "a 4 x 4 matrix (tilt, tilt rate, wheel angle, wheel rate)", law.A);
      matrix("law.A", law.A, 4, 4);
      nums("law.B", law.B, 4);
      nums("law.K", law.K, 4);
      const p = Array.isArray(law.C) ? law.C.length : 0;
      if (p < 1 || p > 3) fail("law.C", "1 to 3 rows (tilt, tilt rate, wheel angle) of 4", law.C);
      matrix("law.C", law.C, p, 4);
      matrix("law.L", law.L, 4, p);
      if (law.reference !== undefined && law.reference !== null) nums("law.reference", law.reference, 4);
      pos("law.sample_time", law.sample_time);
      num("law.speed_reference", law.speed_reference ?? 0);
      units("law.units", law.units, h);
    }
  }
  const b = obj("body", config.body);
  for (const k of ["d0", "d1", "cu0", "cu1", "cF0", "cF1", "kw", "kg"]) num(`body.${k}`, b[k]);
  pos("body.R", b.R);
  pos("body.g", b.g);
  const imu = obj("imu", config.imu);
  nonneg("imu.height", imu.height);
  for (const k of ["accel_lsb", "gyro_lsb", "alpha_accel", "alpha_gyro"]) pos(`imu.${k}`, imu[k]);
  nums("imu.bias_lsb", imu.bias_lsb, 3);
  bool("imu.noise", imu.noise);
  if (imu.noise) {
    nonneg("imu.accel_sigma", imu.accel_sigma);
    nonneg("imu.gyro_sigma", imu.gyro_sigma);
    const need = 3 * (roundHalfEven(s.duration / h.loop_period) + 1);
    if (imu.draws !== null && imu.draws !== undefined) {
      if (!Array.isArray(imu.draws) || imu.draws.length < need)
        fail("imu.draws", `a list of at least ${need} standard normals (3 per reading)`,
          Array.isArray(imu.draws) ? `${imu.draws.length} numbers` : imu.draws);
    } else if (!Number.isInteger(imu.seed) || imu.seed < 0) {
      fail("imu.seed", "an integer >= 0 when imu.noise has no imu.draws", imu.seed);
    }
  }
  return config;
}

// ---------------------------------------------------------------- the body and the IMU (sim/body.py, sim/imu.py)

/** Body.tilt_acceleration: theta'', rad/s^2, with the wheel acceleration u and the push F held. */
function tiltAcceleration(b, theta, omega, u, force) {
  const s = Math.sin(theta), c = Math.cos(theta);
  return (((b.cF0 + b.cF1 * c) * force - (b.cu0 + b.cu1 * c) * u
    + (b.kw * omega * omega + b.kg) * s) / (b.d0 + b.d1 * c));
}

/** Body.step: one classical Runge-Kutta step of length h; [theta, omega, theta''] at its end. */
function bodyStep(b, theta, omega, u, force, h) {
  const k1 = tiltAcceleration(b, theta, omega, u, force);
  const k2 = tiltAcceleration(b, theta + 0.5 * h * omega, omega + 0.5 * h * k1, u, force);
  const k3 = tiltAcceleration(b, theta + 0.5 * h * (omega + 0.5 * h * k1), omega + 0.5 * h * k2, u, force);
  const k4 = tiltAcceleration(b, theta + h * (omega + 0.5 * h * k2), omega + h * k3, u, force);
  const th = theta + h * (omega + h * (k1 + k2 + k3) / 6.0);
  const w = omega + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
  return [th, w, tiltAcceleration(b, th, w, u, force)];
}

/** specific_force: [f_y, f_z] at height h on the chassis axis, in the chip's axes, m/s^2. */
function specificForce(theta, omega, thetaPP, xPP, height, g) {
  const s = Math.sin(theta), c = Math.cos(theta);
  const ax = xPP + height * (thetaPP * c - omega * omega * s);
  const ay = -height * (thetaPP * s + omega * omega * c) + g;
  return [-(ax * c - ay * s), ax * s + ay * c];
}

/** A seeded stream of standard normals (xorshift32 and Box-Muller), for noise without Python's draws. */
function normals(seed) {
  let x = (seed ^ 0x9e3779b9) >>> 0 || 1, spare = null;
  const uniform = () => { x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0; return (x + 0.5) / 4294967296; };
  return () => {
    if (spare !== null) { const v = spare; spare = null; return v; }
    const r = Math.sqrt(-2.0 * Math.log(uniform())), a = 2.0 * Math.PI * uniform();
    spare = r * Math.sin(a);
    return r * Math.cos(a);
  };
}

/** ImuModel: the DLPF state, bias, noise and the 16-bit reading. */
function makeImu(cfg) {
  const imu = { fy: 0.0, fz: 0.0, rate: 0.0, cfg, k: 0, next: null };
  if (cfg.noise && !cfg.draws) imu.next = normals(cfg.seed);
  return imu;
}
function imuReset(imu, fy, fz, rate) { imu.fy = fy; imu.fz = fz; imu.rate = rate; }
function imuAdvance(imu, fy, fz, rate) {
  const a = imu.cfg.alpha_accel, b = imu.cfg.alpha_gyro;
  imu.fy = a * imu.fy + (1.0 - a) * fy;
  imu.fz = a * imu.fz + (1.0 - a) * fz;
  imu.rate = b * imu.rate + (1.0 - b) * rate;
}
function imuRead(imu) {
  const c = imu.cfg;
  let ay = imu.fy * c.accel_lsb + c.bias_lsb[0];
  let az = imu.fz * c.accel_lsb + c.bias_lsb[1];
  let gx = imu.rate * c.gyro_lsb + c.bias_lsb[2];
  if (c.noise) {
    const d = c.draws, k = imu.k;
    const n0 = d ? d[k] : imu.next(), n1 = d ? d[k + 1] : imu.next(), n2 = d ? d[k + 2] : imu.next();
    imu.k += 3;
    ay += c.accel_sigma * n0;
    az += c.accel_sigma * n1;
    gx += c.gyro_sigma * n2;
  }
  return [int16(ay), int16(az), int16(gx)];
}

// ---------------------------------------------------------------- the firmware (sim/firmware.py)

/** dPID (Apêndices XII-XIII): the velocity-form PID. */
function makeDpid(gains, outMin, outMax, taAsPrinted) {
  return { kp: gains[0], ki: gains[1], kd: gains[2], outMin, outMax, taAsPrinted, uk: 0, uk1: 0, ek: 0, ek1: 0, ek2: 0 };
}
function dpidUpdate(p, setpoint, input, ta) {
  if (p.taAsPrinted) ta = 1.0;
  const a = p.kp + p.ki * ta / 2.0 + p.kd / ta;
  const b = -p.kp + p.ki * ta / 2.0 - 2.0 * p.kd / ta;
  const c = p.kd / ta;
  p.ek = setpoint - input;
  let uk = p.uk1 + a * p.ek + b * p.ek1 + c * p.ek2;
  uk = uk < p.outMin ? p.outMin : (uk > p.outMax ? p.outMax : uk);
  p.uk = uk; p.ek2 = p.ek1; p.ek1 = p.ek; p.uk1 = uk;
  return uk;
}
function dpidReset(p) { p.uk = p.uk1 = 0.0; p.ek = p.ek1 = p.ek2 = 0.0; }

/** ramp (Apêndices XVI-XVII), in 32-bit floats as on the ATmega32U4. */
function makeRamp(r) {
  return { inc: Math.fround(r[0]), dec: Math.fround(r[1]), limit: Math.fround(r[2]), dir: 0, value: 0 };
}
function rampSetpoint(r) {
  let v = r.value;
  if (r.dir === 0) {
    if (v > r.dec) v = Math.fround(v - r.dec);
    else if (v < -r.dec) v = Math.fround(v + r.dec);
    else v = 0;
  } else if (r.dir < 0) {
    if (v > -r.limit) v = Math.fround(v - r.inc);
  } else if (v < r.limit) v = Math.fround(v + r.inc);
  r.value = v;
  return v;
}

/** timer_period: [OCRnA, dir] that setSpeedMotorN writes for the limited speed. */
export function timerPeriod(k, speed, directionSpeed) {
  if (speed === 0) return [k.timer_max, 0];
  let value, dir;
  if (directionSpeed > 0) { value = k.timer_hz / (speed * k.pulses_per_unit); dir = 1; }
  else { value = k.timer_hz / (-speed * k.pulses_per_unit); dir = -1; }
  if (Number.isNaN(value)) throw new Error("twin: a motor speed is not a number (the law's output diverged)");
  let period = Math.trunc(pyMax(pyMin(value, LONG_MAX), -LONG_MAX - 1));   // float -> long truncates
  if (period > k.timer_max) period = k.timer_max;
  return [((period % 65536) + 65536) % 65536, dir];
}
function stepRate(k, ocr, dir) { return dir === 0 ? 0.0 : dir * k.timer_hz / (ocr + 1); }

function makeFirmware(config, law) {
  const o = config.options, k = config.constants;
  const fw = {
    o, k, law,
    speedPid: makeDpid(o.speed_gains, -k.angle_limit, k.angle_limit, o.ta_as_printed),
    stabilityPid: makeDpid(o.stability_gains, -k.speed_limit, k.speed_limit, o.ta_as_printed),
    velocidade: makeRamp(k.speed_ramp), giro: makeRamp(k.steer_ramp), angulo: makeRamp(k.angle_ramp),
    stabilityStatus: true, speedStatus: o.speed_status, balancing: false,
    angle: 0, previousAngle: 0, currentAngle: 0, angularVelocity: 0, targetAngle: 0, angleOffset: 0,
    currentSpeed: 0, estimatedSpeed: 0, speedFiltered: 0, speedMotor: [0, 0], ocr: [k.timer_max, k.timer_max],
    dir: [0, 0], steps: [0, 0], controlOutput: 0, steering: 0, throttle: 0, gyroRate: 0,
    gains: { speed: o.speed_gains.slice(), stability: o.stability_gains.slice() }, eeprom: null,
  };
  return fw;
}
function setPid(p, g) { p.kp = pyMax(g[0], 0.0); p.ki = pyMax(g[1], 0.0); p.kd = pyMax(g[2], 0.0); return [p.kp, p.ki, p.kd]; }
function readEeprom(fw) {
  const e = fw.eeprom ?? [fw.o.speed_gains, fw.o.stability_gains, 0.0];
  fw.angleOffset = e[2];
  fw.gains.speed = setPid(fw.speedPid, e[0]);
  fw.gains.stability = setPid(fw.stabilityPid, e[1]);
}
function firmwareSetup(fw, ay, az) { fw.angle = Math.atan2(ay, az) * (180.0 / Math.PI); readEeprom(fw); }

/** computeAngle(dt): the complementary filter of Eq. (103). */
function computeAngle(fw, ay, az, gx, dt) {
  const roll = Math.atan2(ay, az) * (180.0 / Math.PI);
  fw.gyroRate = gx / fw.k.gyro_scale;
  fw.angle = (1.0 - dt) * (fw.angle + gx / fw.k.gyro_scale * dt) + dt * roll;
  return fw.angle;
}

/** setSpeedMotor1 (motor 0) / setSpeedMotor2 (1): MAX_ACCEL, then the timer. */
function setSpeedMotor(fw, m, tspeed) {
  const k = fw.k;
  let speed = fw.speedMotor[m];
  if (speed - tspeed > k.max_accel) speed -= k.max_accel;
  else if (speed - tspeed < -k.max_accel) speed += k.max_accel;
  else speed = tspeed;
  fw.speedMotor[m] = speed;
  const testsCommand = m === 0 && fw.o.motor1_direction === "tspeed";
  [fw.ocr[m], fw.dir[m]] = timerPeriod(k, speed, testsCommand ? tspeed : speed);
  if (fw.o.exact_timer) {
    if (speed === 0) { fw.ocr[m] = k.timer_max; fw.dir[m] = 0; }
    else { fw.ocr[m] = k.timer_hz / (Math.abs(speed) * k.pulses_per_unit) - 1.0; fw.dir[m] = speed > 0 ? 1 : -1; }
  }
}

/** loop(): one period, from the IMU reading to the two timer periods. */
function firmwareLoop(fw, ay, az, gx, dt) {
  const k = fw.k;
  fw.previousAngle = fw.currentAngle;
  fw.currentAngle = computeAngle(fw, ay, az, gx, dt) + fw.angleOffset;
  fw.currentSpeed = (fw.speedMotor[0] + fw.speedMotor[1]) / 2.0;
  fw.angularVelocity = (fw.currentAngle - fw.previousAngle) / dt;
  fw.estimatedSpeed = -fw.currentSpeed + fw.angularVelocity;
  fw.speedFiltered = k.speed_filter[0] * fw.speedFiltered + k.speed_filter[1] * fw.estimatedSpeed;
  if (!fw.balancing && Math.abs(fw.currentAngle) < fw.o.engage_angle && fw.stabilityStatus) {
    fw.balancing = true;
    dpidReset(fw.speedPid);
    dpidReset(fw.stabilityPid);
    if (fw.law) fw.law.reset();
  }
  if (fw.balancing && fw.law) {
    fw.controlOutput = fw.law.update(fw);
  } else if (fw.balancing) {
    if (fw.speedStatus) {
      fw.throttle = rampSetpoint(fw.velocidade);
      fw.targetAngle = dpidUpdate(fw.speedPid, fw.throttle, fw.speedFiltered, dt);
    } else {
      dpidReset(fw.speedPid);
      fw.targetAngle = rampSetpoint(fw.angulo);
    }
    if (fw.stabilityStatus) {
      fw.controlOutput = dpidUpdate(fw.stabilityPid, fw.targetAngle, fw.currentAngle, dt);
    } else {
      fw.controlOutput = 0.0;
      dpidReset(fw.stabilityPid);
    }
  }
  if (fw.balancing) {
    fw.steering = rampSetpoint(fw.giro);
    setSpeedMotor(fw, 0, clamp(fw.controlOutput + fw.steering, -k.speed_limit, k.speed_limit));
    setSpeedMotor(fw, 1, clamp(fw.controlOutput - fw.steering, -k.speed_limit, k.speed_limit));
  }
  if (Math.abs(fw.currentAngle) > fw.o.stop_angle || !fw.stabilityStatus) {
    fw.balancing = false;
    fw.targetAngle = 0.0;
    fw.controlOutput = 0.0;
    setSpeedMotor(fw, 0, 0.0);
    setSpeedMotor(fw, 1, 0.0);
    fw.steps = [0, 0];
    fw.throttle = 0.0;
    fw.steering = 0.0;
  }
}

/** serialData() for one received character (the Bluetooth commands). */
function serialCommand(fw, ch) {
  const st = fw.k.serial_steps;
  const gainSteps = { I: ["speed", 0, st[0], fw.speedPid], J: ["speed", 1, st[1], fw.speedPid],
    K: ["speed", 2, st[2], fw.speedPid], X: ["stability", 0, st[3], fw.stabilityPid],
    Y: ["stability", 1, st[4], fw.stabilityPid], Z: ["stability", 2, st[5], fw.stabilityPid] };
  const g = gainSteps[ch.toUpperCase()];
  if (g) {
    const [which, i, step, pid] = g, gains = fw.gains[which];
    gains[i] = pyMax(gains[i] + (ch === ch.toUpperCase() ? step : -step), 0.0);
    pid[["kp", "ki", "kd"][i]] = gains[i];
  } else if (ch === "O" || ch === "o") fw.angleOffset += ch === "O" ? st[6] : -st[6];
  else if (ch === "H") fw.speedStatus = !fw.speedStatus;
  else if (ch === "E") fw.stabilityStatus = !fw.stabilityStatus;
  else if (ch === "T" || ch === "f" || ch === "b") {
    const d = { T: 0, f: 1, b: -1 }[ch];
    fw.velocidade.dir = d; fw.angulo.dir = d;
  } else if (ch === "t" || ch === "l" || ch === "r") fw.giro.dir = { t: 0, l: 1, r: -1 }[ch];
  else if (ch === "S") fw.eeprom = [fw.gains.speed.slice(), fw.gains.stability.slice(), fw.angleOffset];
  else if (ch === "U") readEeprom(fw);
}

// ---------------------------------------------------------------- the balance laws (sim/laws.py)

function makeUnits(u, k) {
  const rpp = 2.0 * Math.PI / (k.full_steps * u.microstep);
  const ratePerUnit = u.wiring_sign * k.pulses_per_unit * rpp;
  return {
    tilt: (fw) => fw.currentAngle * (Math.PI / 180.0),
    tiltRate: (fw) => fw.gyroRate * (Math.PI / 180.0),
    wheelAngle: (fw) => 0.5 * (fw.steps[0] + fw.steps[1]) * rpp * u.wiring_sign,
    wheelRate: (fw) => 0.5 * (fw.speedMotor[0] + fw.speedMotor[1]) * ratePerUnit,
    toSpeed: (w) => w / ratePerUnit,
  };
}

/** PIDLaw: kp + ki/s + kd s/(tau s + 1) on the tilt error (rad), output the wheel rate; Tustin. */
function makePidLaw(c, hardware, k) {
  const u = makeUnits(c.units ?? hardware, k), T = c.sample_time, tau = c.tau;
  const law = { reference: c.reference ?? 0.0, i: 0.0, d: 0.0, e: 0.0, units: u, T };
  law.reset = () => { law.i = law.d = law.e = 0.0; };
  law.output = (error) => {
    law.i += c.ki * T / 2.0 * (error + law.e);
    law.d = ((2.0 * tau - T) * law.d + 2.0 * c.kd * (error - law.e)) / (2.0 * tau + T);
    law.e = error;
    return c.kp * error + law.i + law.d;
  };
  law.update = (fw) => u.toSpeed(law.output(law.reference - u.tilt(fw)));
  return law;
}

/** CascadeLaw: an outer PI on the ground speed sets the inner PID's tilt reference. */
function makeCascadeLaw(c, hardware, k) {
  const inner = makePidLaw(c.inner, hardware, k), u = inner.units, T = inner.T, lim = c.tilt_limit;
  const sref = c.speed_reference ?? 0.0;
  const law = { i: 0.0, v: 0.0 };
  law.reset = () => { law.i = law.v = 0.0; inner.reset(); };
  law.update = (fw) => {
    const speed = c.radius * (u.wheelRate(fw) + u.tiltRate(fw));
    const alpha = T / (c.speed_filter + T);
    law.v += alpha * (speed - law.v);
    const error = sref - law.v;
    law.i += c.outer_ki * error * T;
    law.i = clamp(law.i, -lim, lim);
    inner.reference = clamp(c.outer_kp * error + law.i, -lim, lim);
    return inner.update(fw);
  };
  return law;
}

function dot(row, vec) { let s = 0.0; for (let j = 0; j < row.length; j++) s += row[j] * vec[j]; return s; }

/** StateFeedbackLaw: u = -K (x^ - x_ref) with a current-form steady-state estimator. */
function makeStateFeedbackLaw(c, hardware, k) {
  const u = makeUnits(c.units ?? hardware, k), T = c.sample_time, A = c.A, B = c.B, C = c.C, L = c.L, K = c.K;
  const ref0 = c.reference ?? [0, 0, 0, 0], sref = c.speed_reference ?? 0.0;
  const measure = (fw) => [u.tilt(fw), u.tiltRate(fw), u.wheelAngle(fw)].slice(0, C.length);
  const law = { x: [0, 0, 0, 0], u: 0.0, w: 0.0, fresh: true, ref: ref0.slice() };
  law.reset = () => { law.x = [0, 0, 0, 0]; law.u = 0.0; law.w = 0.0; law.fresh = true; law.ref = ref0.slice(); };
  law.update = (fw) => {
    const wNow = u.wheelRate(fw);
    if (law.fresh) {
      measure(fw).forEach((v, i) => { law.x[i] = v; });
      law.x[3] = law.w = wNow;
      law.fresh = false;
    }
    law.u = (wNow - law.w) / T;
    law.w = wNow;
    const prior = A.map((row, i) => dot(row, law.x) + B[i] * law.u);
    prior[3] = wNow;
    const measured = measure(fw);
    const innovation = C.map((row, r) => measured[r] - dot(row, prior));
    const x = prior.map((p, i) => p + dot(L[i], innovation));
    x[3] = wNow;
    law.x = x;
    if (sref) { law.ref[2] += sref * T; law.ref[3] = sref; }
    const accel = -dot(K, x.map((xi, i) => xi - law.ref[i]));
    return u.toSpeed(wNow + accel * T);
  };
  return law;
}

function makeLaw(config) {
  const c = config.law;
  if (c === null || c === undefined) return null;
  const make = { pid: makePidLaw, cascade: makeCascadeLaw, "state-feedback": makeStateFeedbackLaw }[c.type];
  return make(c, config.hardware, config.constants);
}

// ---------------------------------------------------------------- one run (sim/twin.py's run)

/** Run the twin on config (coursekit.views.twin_web.config); see the module header. */
export function run(config) {
  checkConfig(config);
  const s = config.scenario, h = config.hardware, k = config.constants, b = config.body, ic = config.imu;
  const T = h.loop_period, n = roundHalfEven(s.duration / T), DEG = 180.0 / Math.PI, fallen = k.fallen;
  const imu = makeImu(ic);
  let theta = s.initial_tilt * (Math.PI / 180.0), omega = s.initial_rate * (Math.PI / 180.0);
  const f0 = specificForce(theta, 0.0, 0.0, 0.0, ic.height, b.g);
  imuReset(imu, f0[0], f0[1], 0.0);
  const fw = makeFirmware(config, makeLaw(config));
  const r0 = imuRead(imu);
  firmwareSetup(fw, r0[0], r0[1]);
  if (s.angle_ramp) {
    fw.angulo.inc = Math.fround(s.angle_ramp[0]);
    fw.angulo.dec = Math.fround(s.angle_ramp[1]);
    fw.angulo.limit = Math.fround(s.angle_ramp[2]);
  }
  const out = { t: [], tilt: [], rate: [], estimate: [], target: [], command: [], motor_speed: [], step_rate: [],
    wheel_rate: [], x: [], balancing: [], accel: [], push_force: [], tilt_acc: [], imu_raw: [], steps: [] };
  const commands = (s.commands ?? []).slice().sort((p, q) => p[0] - q[0]);
  let ci = 0;
  const phase = [0.0, 0.0];
  const rpp = 2.0 * Math.PI / (k.full_steps * h.microstep) * h.wiring_sign;
  let wheelRate = 0.0, phi = 0.0, thpp = 0.0, fell = false;
  const push = s.push ?? null;
  for (let i = 0; i < n; i++) {
    const t = i * T;
    while (ci < commands.length && commands[ci][0] <= t + 1e-12) serialCommand(fw, commands[ci++][1]);
    const reading = imuRead(imu);
    firmwareLoop(fw, reading[0], reading[1], reading[2], T);
    const f1 = stepRate(k, fw.ocr[0], fw.dir[0]), f2 = stepRate(k, fw.ocr[1], fw.dir[1]);
    for (const [m, f] of [[0, f1], [1, f2]]) {
      phase[m] += Math.abs(f) * T;
      const whole = Math.trunc(phase[m]);
      phase[m] -= whole;
      if (fw.dir[m] !== 0) fw.steps[m] += fw.dir[m] * whole;     // ISR(TIMERn_COMPA_vect), whole times
    }
    const newRate = 0.5 * (f1 + f2) * rpp;
    const u = (newRate - wheelRate) / T;
    let force = 0.0;
    if (push) {
      const overlap = pyMin(t + T, push.start + push.duration) - pyMax(t, push.start);
      force = overlap > 0 ? push.force * overlap / (t + T - t) : 0.0;
    }
    out.t.push(t); out.tilt.push(theta * DEG); out.rate.push(omega * DEG);
    out.estimate.push(fw.currentAngle); out.target.push(fw.targetAngle); out.command.push(fw.controlOutput);
    out.motor_speed.push([fw.speedMotor[0], fw.speedMotor[1]]); out.step_rate.push([f1, f2]);
    out.balancing.push(fw.balancing); out.imu_raw.push(reading);
    [theta, omega, thpp] = bodyStep(b, theta, omega, u, force, T);
    phi += 0.5 * (wheelRate + newRate) * T;
    wheelRate = newRate;
    const xPP = b.R * (u + thpp);
    const f = specificForce(theta, omega, thpp, xPP, ic.height, b.g);
    imuAdvance(imu, f[0], f[1], omega);
    out.wheel_rate.push(wheelRate); out.x.push(b.R * (phi + theta)); out.accel.push(u);
    out.push_force.push(force); out.tilt_acc.push(thpp); out.steps.push([fw.steps[0], fw.steps[1]]);
    if (fell || Math.abs(theta) * DEG > fallen || !Number.isFinite(theta)) {
      fell = true;
      if (!s.continue_after_fall || !Number.isFinite(theta)) break;
      theta = Math.sign(theta) * fallen * (Math.PI / 180.0); omega = 0.0; thpp = 0.0;
    }
  }
  const on = out.balancing.indexOf(true);
  const off = on < 0 ? -1 : out.balancing.indexOf(false, on);
  return { ...out, fell, n: out.t.length, engage_time: on < 0 ? null : out.t[on], stop_time: off < 0 ? null : out.t[off] };
}

