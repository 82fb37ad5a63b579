// State feedback u = -K (x^ - x_ref) on (tilt, tilt rate, wheel angle, wheel rate), u the
// wheel acceleration, integrated over one period into a wheel-rate command; the state from
// a current-form estimator x^ = x^- + L (y - C x^-), x^- = A x^ + B u, on the measured tilt,
// tilt rate and wheel angle (the first CK_SF_P of them), started from the first measurement
// when balancing begins. The wheel rate is known exactly.
static real_t ck_sf_x[CK_SF_N];
static real_t ck_sf_u, ck_sf_w;
static bool ck_sf_fresh;
static real_t ck_sf_k[CK_SF_N] = {CK_SF_K[0], CK_SF_K[1], CK_SF_K[2], CK_SF_K[3]};   // a host may set them

static void ck_law_reset() {
    for (uint8_t i = 0; i < CK_SF_N; i++) ck_sf_x[i] = 0;
    ck_sf_u = 0;
    ck_sf_w = 0;
    ck_sf_fresh = true;
}

static void ck_law_setup() { ck_law_reset(); }

static real_t ck_law_update(real_t) {
    const real_t w_now = ck_wheel_rate();
    const real_t measured[3] = {ck_tilt(), ck_tilt_rate(), ck_wheel_angle()};
    if (ck_sf_fresh) {                                  // no prior yet: take the measurements
        for (uint8_t r = 0; r < CK_SF_P; r++) ck_sf_x[r] = measured[r];
        ck_sf_x[CK_SF_WHEEL_RATE] = ck_sf_w = w_now;
        ck_sf_fresh = false;
    }
    ck_sf_u = (w_now - ck_sf_w) / CK_SF_T;              // the acceleration the motors realized
    ck_sf_w = w_now;
    real_t prior[CK_SF_N];
    for (uint8_t i = 0; i < CK_SF_N; i++) {
        real_t s = 0;
        for (uint8_t j = 0; j < CK_SF_N; j++) s += CK_SF_A[i][j] * ck_sf_x[j];
        prior[i] = s + CK_SF_B[i] * ck_sf_u;
    }
    prior[CK_SF_WHEEL_RATE] = w_now;
    real_t innovation[CK_SF_P];
    for (uint8_t r = 0; r < CK_SF_P; r++) {
        real_t s = 0;
        for (uint8_t j = 0; j < CK_SF_N; j++) s += CK_SF_C[r][j] * prior[j];
        innovation[r] = measured[r] - s;
    }
    for (uint8_t i = 0; i < CK_SF_N; i++) {
        real_t s = 0;
        for (uint8_t r = 0; r < CK_SF_P; r++) s += CK_SF_L[i][r] * innovation[r];
        ck_sf_x[i] = prior[i] + s;
    }
    ck_sf_x[CK_SF_WHEEL_RATE] = w_now;
    real_t kx = 0;
    for (uint8_t i = 0; i < CK_SF_N; i++) kx += ck_sf_k[i] * (ck_sf_x[i] - CK_SF_REFERENCE[i]);
    const real_t accel = -kx;
    return ck_to_speed(w_now + accel * CK_SF_T);
}

#define CK_LAW_PARAMS {"k1", &ck_sf_k[0]}, {"k2", &ck_sf_k[1]}, {"k3", &ck_sf_k[2]}, {"k4", &ck_sf_k[3]}
void ck_params_changed() {}
