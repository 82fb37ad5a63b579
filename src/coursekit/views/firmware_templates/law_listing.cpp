// The listing's cascade (Apendices XI and XIII): a speed PID sets the target angle of a
// stability PID, both in the velocity form of dPID::updatePID.
class DPID {
public:
    DPID(real_t kp, real_t ki, real_t kd, real_t out_min, real_t out_max)
        : kp_(kp), ki_(ki), kd_(kd), out_min_(out_min), out_max_(out_max) { reset(); }
    real_t update(real_t setpoint, real_t input, real_t ta) {
        if (CK_TA_AS_PRINTED) ta = CK_TA_PRINTED;                        // updatePID overwrites its period
        const real_t a = kp_ + ki_ * ta / 2.0 + kd_ / ta;
        const real_t b = -kp_ + ki_ * ta / 2.0 - 2.0 * kd_ / ta;
        const real_t c = kd_ / ta;
        ek_ = setpoint - input;
        real_t uk = uk1_ + a * ek_ + b * ek1_ + c * ek2_;
        uk = (uk < out_min_) ? out_min_ : ((uk > out_max_) ? out_max_ : uk);
        ek2_ = ek1_;
        ek1_ = ek_;
        uk1_ = uk;
        return uk;
    }
    void reset() { uk1_ = 0; ek_ = 0; ek1_ = 0; ek2_ = 0; }
    // setPID: a negative gain becomes 0.
    void set_gains(real_t kp, real_t ki, real_t kd) {
        kp_ = (kp < 0) ? 0 : kp;
        ki_ = (ki < 0) ? 0 : ki;
        kd_ = (kd < 0) ? 0 : kd;
    }
private:
    real_t kp_, ki_, kd_, out_min_, out_max_;
    real_t uk1_, ek_, ek1_, ek2_;
};

static DPID ck_speed_pid(CK_SPEED_KP, CK_SPEED_KI, CK_SPEED_KD, -CK_ANGLE_LIMIT, CK_ANGLE_LIMIT);
static DPID ck_stability_pid(CK_STABILITY_KP, CK_STABILITY_KI, CK_STABILITY_KD, -CK_MAX_SPEED, CK_MAX_SPEED);
static Ramp ck_speed_ramp(CK_SPEED_RAMP_INC, CK_SPEED_RAMP_DEC, CK_SPEED_RAMP_LIMIT);   // velocidade
static Ramp ck_angle_ramp(CK_ANGLE_RAMP_INC, CK_ANGLE_RAMP_DEC, CK_ANGLE_RAMP_LIMIT);   // angulo

static void ck_law_reset() {
    ck_speed_pid.reset();
    ck_stability_pid.reset();
}

// The gains as loaded, which a host may set (setPID's rule applies: a negative gain becomes 0).
static real_t ck_listing_gains[6] = {CK_SPEED_KP, CK_SPEED_KI, CK_SPEED_KD,
                                     CK_STABILITY_KP, CK_STABILITY_KI, CK_STABILITY_KD};

void ck_params_changed() {
    ck_speed_pid.set_gains(ck_listing_gains[0], ck_listing_gains[1], ck_listing_gains[2]);
    ck_stability_pid.set_gains(ck_listing_gains[3], ck_listing_gains[4], ck_listing_gains[5]);
}

#define CK_LAW_PARAMS {"speed_kp", &ck_listing_gains[0]}, {"speed_ki", &ck_listing_gains[1]}, \
    {"speed_kd", &ck_listing_gains[2]}, {"stab_kp", &ck_listing_gains[3]}, {"stab_ki", &ck_listing_gains[4]}, \
    {"stab_kd", &ck_listing_gains[5]}

static void ck_law_setup() {
    ck_speed_ramp.reset(CK_SPEED_RAMP_INC, CK_SPEED_RAMP_DEC, CK_SPEED_RAMP_LIMIT);
    ck_angle_ramp.reset(CK_ANGLE_RAMP_INC, CK_ANGLE_RAMP_DEC, CK_ANGLE_RAMP_LIMIT);
    ck_params_changed();
    ck_law_reset();
}

static real_t ck_law_update(real_t dt) {
    if (ck_speed_status) {
        ck_throttle = ck_speed_ramp.setpoint();
        ck_target_angle = ck_speed_pid.update(ck_throttle, ck_speed_filtered, dt);
    } else {
        ck_speed_pid.reset();
        ck_target_angle = ck_angle_ramp.setpoint();
    }
    if (ck_stability_status) return ck_stability_pid.update(ck_target_angle, ck_current_angle, dt);
    ck_stability_pid.reset();
    return 0;
}
