static void ck_law_reset() { ck_pid.reset(); }

static void ck_law_setup() {
    ck_pid.reference = CK_PID_REFERENCE;
    ck_law_reset();
}

static real_t ck_law_update(real_t) { return ck_pid_update(); }
