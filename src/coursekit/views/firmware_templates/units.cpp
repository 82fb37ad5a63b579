// ---------------------------------------------------------------- the plant's units (coursekit.sim.laws.Units)
static inline real_t ck_tilt() { return ck_current_angle * CK_DEG_TO_RAD; }
static inline real_t ck_tilt_rate() { return ck_gyro_rate * CK_DEG_TO_RAD; }
static inline real_t ck_wheel_angle() {
    const int32_t pulses = ck_read_steps(0) + ck_read_steps(1);
    return 0.5 * (real_t)pulses * CK_RAD_PER_PULSE * CK_WIRING_SIGN;
}
static inline real_t ck_wheel_rate() { return 0.5 * (ck_speed_motor[0] + ck_speed_motor[1]) * CK_RATE_PER_UNIT; }
static inline real_t ck_to_speed(real_t wheel_rate) { return wheel_rate / CK_RATE_PER_UNIT; }
