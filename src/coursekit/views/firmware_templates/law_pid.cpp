// A PID on the tilt error e = reference - tilt (rad), with a filtered derivative,
// C(s) = kp + ki/s + kd s / (tau s + 1), by Tustin's rule at the law's sample time;
// its output is a wheel rate (rad/s), turned into speed units.
struct CkPid {
    real_t kp, ki, kd, tau, sample_time, reference;
    real_t i, d, e;
    void reset() { i = 0; d = 0; e = 0; }
    real_t output(real_t error) {
        i += ki * sample_time / 2.0 * (error + e);
        d = ((2.0 * tau - sample_time) * d + 2.0 * kd * (error - e)) / (2.0 * tau + sample_time);
        e = error;
        return kp * error + i + d;
    }
};

static CkPid ck_pid = {CK_PID_KP, CK_PID_KI, CK_PID_KD, CK_PID_TAU, CK_PID_T, CK_PID_REFERENCE, 0, 0, 0};

static real_t ck_pid_update() { return ck_to_speed(ck_pid.output(ck_pid.reference - ck_tilt())); }
