static void ck_law_reset() { ck_pid.reset(); }

static void ck_law_setup() {
    ck_pid.reference = CK_PID_REFERENCE;
    ck_law_reset();
}

static real_t ck_law_update(real_t) { return ck_pid_update(); }

#define CK_LAW_PARAMS {"kp", &ck_pid.kp}, {"ki", &ck_pid.ki}, {"kd", &ck_pid.kd}, {"tau", &ck_pid.tau}
void ck_params_changed() {}
