/* harness.c - processor in the loop: the robot's firmware image (.elf) on simavr's ATmega32U4.
 *
 * Part of coursekit (coursekit.views.firmware_pil builds and drives it; edit both together).
 * The harness runs the exact image that would be flashed, at 16 MHz, with
 *   - an MPU-6050 on the TWI bus (address 0x68): a register file with auto-increment, WHO_AM_I,
 *     PWR_MGMT_1's reset and sleep bits, and a start-up delay after wake-up during which the
 *     accelerometer and gyro registers read 0 (the temperature sensor answers); its 14 sensor bytes
 *     (ACCEL_XOUT_H .. GYRO_ZOUT_L) are set by the driver;
 *   - the STEP, DIR and ENABLE pins of the two A4988 drivers: every rising edge of a STEP pin is
 *     counted with the levels its DIR and ENABLE pins have at that instant.
 * It speaks a line protocol on stdin/stdout with the Python driver:
 *   tick MAX     run until the firmware starts the next burst read of the sensor registers (the
 *                instant the driver must answer for) or MAX cycles have passed; prints one line
 *                "tick <reason> <cycle> <pulses...> <pins...> <counters...>" (see report()).
 *   imu v0 .. v6 the seven 16-bit sensor words (ax ay az temp gx gy gz) the next reads return.
 *   regs         prints the register file (128 bytes, hex) as written by the firmware.
 *   data ADDR    prints one byte of the data space (an I/O register: TWBR is 0xB8 on the 32U4).
 *   profile      prints where the cycles went since the last profile (see print_profile()), and
 *                starts a new count.
 *   uart         prints the bytes the firmware sent on USART1 (Serial1) since the last uart, in hex.
 *   send HEX     puts bytes into USART1's receiver, as a host on the serial line would.
 *   eeprom N     prints the first N bytes of the EEPROM, in hex.
 *   quit
 * Options: harness ELF [--startup-cycles N] [--absent] [--mcu NAME] [--frequency HZ]
 *          [--whoami V] (the chip's WHO_AM_I answer: 0x68 for an MPU-6050)
 *          [--vanish-after-cycles N [--return-after-cycles M]] (the sensor stops answering at
 *          cycle N, a loose wire, and answers again from cycle M)
 *          [--wait-pc LO:HI] (byte addresses of micros(), where loop() waits for its period)
 *          [--step-vectors A,B] (the step timers' compare vectors: 17 and 32 on the 32U4)
 *          [--eeprom FILE] (the EEPROM's first bytes at power-up; the rest reads 0xFF, erased)
 *          [--release-addr HEX] (a data-space byte the firmware sets when its setup() is done: a
 *          tick also stops, reason "release", the first time it reads non-zero)
 *
 * The profile. Each instruction's cycles go to the interrupt running (simavr's stack of running
 * vectors), else to the phase of loop(): from the STOP of a sensor burst read to the first entry
 * into micros() is the control computation; micros() and the wait around it are not counted; the
 * sensor read is timed from the START of its pointer write to its STOP (bus time, whatever runs).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <simavr/avr_eeprom.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_twi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>

#define MPU_ADDRESS 0x68
#define REG_SENSORS 0x3B
#define N_SENSOR_BYTES 14
#define REG_PWR_MGMT_1 0x6B
#define REG_WHO_AM_I 0x75

typedef struct { char port; int bit; } pin_t;
/* The course's board file (views/firmware_templates): motor 1 STEP PC6, DIR PD4, ENABLE PD7;
 * motor 2 STEP PB4, DIR PE6, ENABLE PB5; LED PB6. */
static const pin_t STEP[2] = {{'C', 6}, {'B', 4}}, DIR[2] = {{'D', 4}, {'E', 6}}, ENABLE[2] = {{'D', 7}, {'B', 5}};
static const pin_t LED = {'B', 6};

static avr_t *avr;
static avr_irq_t *mpu_irq;
static uint8_t regs[128];
static uint8_t sensors[N_SENSOR_BYTES];
static int absent = 0, selected = 0, written = 0, reading_burst = 0, burst_bytes = 0;
static uint8_t pointer = 0;
static uint8_t whoami = MPU_ADDRESS;
static uint64_t vanish_at = 0, return_at = 0, stuck_at = 0, unstuck_at = 0;
static long stuck_reads = 0, stalls = 0;
static uint64_t stall_at = 0, unstall_at = 0;
#define TWI_VECTOR 36     /* the ATmega32U4's TWI_vect */
static int awake = 0;
static uint64_t wake_cycle = 0, startup_cycles = 0;
static volatile int sample_started = 0;
/* counters since the last report, and totals */
static long pulses[2][2][2];          /* [motor][dir level][enable level] */
static int dir_level[2], enable_level[2], led_level;
static long bursts = 0, whoami_reads = 0, register_writes = 0, naks = 0;
/* USART1's output, kept until the driver asks for it */
#define UART_BUFFER (1 << 20)
static uint8_t uart_out[UART_BUFFER];
static size_t uart_len = 0;
static long uart_dropped = 0;
/* the profile */
static uint32_t wait_lo = 0, wait_hi = 0;
static int step_vector[2] = {17, 32};
enum { PHASE_OTHER, PHASE_CONTROL };
static int phase = PHASE_OTHER;
static uint64_t control_cycles = 0, control_max = 0, control_sum = 0, control_count = 0;
static uint64_t read_start = 0, read_max = 0, read_sum = 0, read_count = 0;
static uint64_t step_isr_cycles = 0, other_isr_cycles = 0, profile_start = 0, step_isr_max = 0, step_isr_this = 0;
static long step_isr_entries = 0;
static uint64_t transaction_start = 0;
static uint32_t release_addr = 0;
static int released = 0;

static void reset_registers(void) {
    memset(regs, 0, sizeof regs);
    regs[REG_PWR_MGMT_1] = 0x40;      /* SLEEP after power-up and after a device reset */
    regs[REG_WHO_AM_I] = whoami;
    awake = 0;
}

static uint8_t read_register(uint8_t reg) {
    if (reg >= REG_SENSORS && reg < REG_SENSORS + N_SENSOR_BYTES) {
        const int temperature = reg == REG_SENSORS + 6 || reg == REG_SENSORS + 7;   /* TEMP_OUT_H, _L */
        if (!awake || (avr->cycle - wake_cycle < startup_cycles && !temperature)) return 0;
        return sensors[reg - REG_SENSORS];
    }
    if (reg == REG_WHO_AM_I) whoami_reads++;
    return regs[reg & 127];
}

static void write_register(uint8_t reg, uint8_t value) {
    register_writes++;
    if (reg == REG_PWR_MGMT_1) {
        if (value & 0x80) { reset_registers(); return; }       /* DEVICE_RESET: back to sleep */
        if (!(value & 0x40) && !awake) { awake = 1; wake_cycle = avr->cycle; }
        if (value & 0x40) awake = 0;
    }
    regs[reg & 127] = value;
}

static void twi_hook(avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    avr_twi_msg_irq_t v;
    v.u.v = value;
    if (v.u.twi.msg & TWI_COND_STOP) {
        if (reading_burst && burst_bytes >= N_SENSOR_BYTES) {
            bursts++;
            const uint64_t d = avr->cycle - read_start;
            read_sum += d; read_count++;
            if (d > read_max) read_max = d;
            phase = PHASE_CONTROL; control_cycles = 0;            /* ck_loop() runs next */
        }
        selected = 0; reading_burst = 0;
    }
    if (v.u.twi.msg & TWI_COND_START) {
        if (!(v.u.twi.addr & 1)) transaction_start = avr->cycle;  /* a write: maybe the pointer's */
        selected = 0; written = 0;
        const int gone = vanish_at && avr->cycle >= vanish_at && !(return_at && avr->cycle >= return_at);
        if (!absent && !gone && (v.u.twi.addr >> 1) == MPU_ADDRESS) {
            selected = v.u.twi.addr;
            avr_raise_irq(mpu_irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, selected, 1));
            if ((v.u.twi.addr & 1) && pointer == REG_SENSORS) {   /* a read from ACCEL_XOUT_H: a sample */
                reading_burst = 1; burst_bytes = 0; sample_started = 1;
                read_start = transaction_start;
            }
        } else if ((v.u.twi.addr >> 1) == MPU_ADDRESS) {
            naks++;
        }
    }
    if (!selected) return;
    if (v.u.twi.msg & TWI_COND_WRITE) {
        avr_raise_irq(mpu_irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, selected, 1));
        if (written == 0) pointer = v.u.twi.data & 127;
        else write_register(pointer, v.u.twi.data), pointer = (pointer + 1) & 127;
        written++;
    }
    if (v.u.twi.msg & TWI_COND_READ) {
        if (stuck_at && avr->cycle >= stuck_at && !(unstuck_at && avr->cycle >= unstuck_at)) {
            stuck_reads++;                                         /* holds SDA: the byte never comes */
            return;
        }
        uint8_t data = read_register(pointer);
        pointer = (pointer + 1) & 127;
        if (reading_burst) burst_bytes++;
        avr_raise_irq(mpu_irq + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_READ, selected, data));
    }
}

static void step_hook(avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    const long motor = (long)param;
    static int last[2];
    if (value && !last[motor]) pulses[motor][dir_level[motor] ? 1 : 0][enable_level[motor] ? 1 : 0]++;
    last[motor] = value ? 1 : 0;
}
static void dir_hook(avr_irq_t *irq, uint32_t value, void *param) { (void)irq; dir_level[(long)param] = value ? 1 : 0; }
static void enable_hook(avr_irq_t *irq, uint32_t value, void *param) { (void)irq; enable_level[(long)param] = value ? 1 : 0; }
static void led_hook(avr_irq_t *irq, uint32_t value, void *param) { (void)irq; (void)param; led_level = value ? 1 : 0; }

static void uart_hook(avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq; (void)param;
    if (uart_len < UART_BUFFER) uart_out[uart_len++] = (uint8_t)value;
    else uart_dropped++;
}

static avr_irq_t *pin_irq(pin_t p) { return avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(p.port), p.bit); }

static void report(const char *reason) {
    /* tick REASON CYCLE  m1:dirlow-enabled m1:dirlow-disabled m1:dirhigh-enabled m1:dirhigh-disabled
     *                    m2:(the same four)  dir1 dir2 en1 en2 led  bursts whoami writes naks awake */
    printf("tick %s %llu", reason, (unsigned long long)avr->cycle);
    for (int m = 0; m < 2; m++)
        for (int d = 0; d < 2; d++)
            for (int e = 0; e < 2; e++) printf(" %ld", pulses[m][d][e]);
    printf(" %d %d %d %d %d %ld %ld %ld %ld %d\n", dir_level[0], dir_level[1], enable_level[0], enable_level[1],
           led_level, bursts, whoami_reads, register_writes, naks, awake);
    fflush(stdout);
    memset(pulses, 0, sizeof pulses);
}

static void print_profile(void) {
    /* profile CYCLES READS READ_MAX READ_SUM CONTROLS CONTROL_MAX CONTROL_SUM STEP_ISR_CYCLES
     *         STEP_ISR_ENTRIES STEP_ISR_MAX OTHER_ISR_CYCLES */
    printf("profile %llu %llu %llu %llu %llu %llu %llu %llu %ld %llu %llu\n",
           (unsigned long long)(avr->cycle - profile_start), (unsigned long long)read_count,
           (unsigned long long)read_max, (unsigned long long)read_sum, (unsigned long long)control_count,
           (unsigned long long)control_max, (unsigned long long)control_sum, (unsigned long long)step_isr_cycles,
           step_isr_entries, (unsigned long long)step_isr_max, (unsigned long long)other_isr_cycles);
    fflush(stdout);
    profile_start = avr->cycle;
    read_max = read_sum = read_count = control_max = control_sum = control_count = 0;
    step_isr_cycles = other_isr_cycles = step_isr_max = 0;
    step_isr_entries = 0;
}

/* One instruction (or one interrupt entry), its cycles counted where they belong. */
static int run_one(void) {
    const uint64_t c0 = avr->cycle;
    const uint8_t depth = avr->interrupts.running_ptr;
    const int vector = depth ? avr->interrupts.running[depth - 1]->vector : -1;
    const uint32_t pc = avr->pc;
    const int state = avr_run(avr);
    const uint64_t d = avr->cycle - c0;
    const uint8_t after = avr->interrupts.running_ptr;
    /* a RETI and the next interrupt's entry can fall in one avr_run(): the stack's depth is then
     * unchanged but its top is another vector */
    const int now = after ? avr->interrupts.running[after - 1]->vector : -1;
    const int left = depth && (after < depth || now != vector);
    const int is_step = vector == step_vector[0] || vector == step_vector[1];
    if (depth) {
        if (is_step) {
            step_isr_cycles += d; step_isr_this += d;
            if (left) {                                            /* its RETI */
                if (step_isr_this > step_isr_max) step_isr_max = step_isr_this;
                step_isr_this = 0;
            }
        } else {
            other_isr_cycles += d;
        }
        if (left && after >= depth && (now == step_vector[0] || now == step_vector[1])) {
            step_isr_entries++; step_isr_this = 0;                 /* straight into a step interrupt */
        }
    } else if (after > depth) {                                   /* an interrupt was entered */
        const int v = avr->interrupts.running[after - 1]->vector;
        if (v == step_vector[0] || v == step_vector[1]) { step_isr_entries++; step_isr_cycles += d; step_isr_this = d; }
        else other_isr_cycles += d;
    } else if (phase == PHASE_CONTROL) {
        if (wait_hi && pc >= wait_lo && pc < wait_hi) {           /* loop() waits for its period */
            phase = PHASE_OTHER;
            control_sum += control_cycles; control_count++;
            if (control_cycles > control_max) control_max = control_cycles;
        } else {
            control_cycles += d;
        }
    }
    return state;
}

int main(int argc, char **argv) {
    const char *mcu = "atmega32u4";
    const char *eeprom_file = NULL;
    uint32_t frequency = 16000000;
    if (argc < 2) { fprintf(stderr, "usage: harness FIRMWARE.elf [options]\n"); return 2; }
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--startup-cycles") && i + 1 < argc) startup_cycles = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--absent")) absent = 1;
        else if (!strcmp(argv[i], "--whoami") && i + 1 < argc) whoami = (uint8_t)strtoul(argv[++i], NULL, 0);
        else if (!strcmp(argv[i], "--vanish-after-cycles") && i + 1 < argc) vanish_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--return-after-cycles") && i + 1 < argc) return_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--stuck-after-cycles") && i + 1 < argc) stuck_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--stall-after-cycles") && i + 1 < argc) stall_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--unstall-after-cycles") && i + 1 < argc) unstall_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--unstuck-after-cycles") && i + 1 < argc) unstuck_at = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--mcu") && i + 1 < argc) mcu = argv[++i];
        else if (!strcmp(argv[i], "--frequency") && i + 1 < argc) frequency = (uint32_t)strtoul(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--wait-pc") && i + 1 < argc) {
            if (sscanf(argv[++i], "%x:%x", &wait_lo, &wait_hi) != 2 || wait_hi <= wait_lo) {
                fprintf(stderr, "harness: --wait-pc takes LO:HI in hex\n"); return 2;
            }
        }
        else if (!strcmp(argv[i], "--step-vectors") && i + 1 < argc) {
            if (sscanf(argv[++i], "%d,%d", &step_vector[0], &step_vector[1]) != 2) {
                fprintf(stderr, "harness: --step-vectors takes A,B\n"); return 2;
            }
        }
        else if (!strcmp(argv[i], "--eeprom") && i + 1 < argc) eeprom_file = argv[++i];
        else if (!strcmp(argv[i], "--release-addr") && i + 1 < argc) release_addr = (uint32_t)strtoul(argv[++i], NULL, 16);
        else { fprintf(stderr, "harness: unknown option %s\n", argv[i]); return 2; }
    }
    elf_firmware_t firmware;
    memset(&firmware, 0, sizeof firmware);
    if (elf_read_firmware(argv[1], &firmware)) { fprintf(stderr, "harness: cannot read %s\n", argv[1]); return 2; }
    avr = avr_make_mcu_by_name(mcu);
    if (!avr) { fprintf(stderr, "harness: simavr has no core %s\n", mcu); return 2; }
    avr_init(avr);
    firmware.frequency = frequency;
    avr_load_firmware(avr, &firmware);
    avr->frequency = frequency;
    avr->log = 0;

    static const char *names[2] = {"8>mpu6050.out", "32<mpu6050.in"};
    mpu_irq = avr_alloc_irq(&avr->irq_pool, 0, 2, names);
    avr_irq_register_notify(mpu_irq + TWI_IRQ_OUTPUT, twi_hook, NULL);
    avr_connect_irq(mpu_irq + TWI_IRQ_INPUT, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
    avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), mpu_irq + TWI_IRQ_OUTPUT);
    for (long m = 0; m < 2; m++) {
        avr_irq_register_notify(pin_irq(STEP[m]), step_hook, (void *)m);
        avr_irq_register_notify(pin_irq(DIR[m]), dir_hook, (void *)m);
        avr_irq_register_notify(pin_irq(ENABLE[m]), enable_hook, (void *)m);
    }
    avr_irq_register_notify(pin_irq(LED), led_hook, NULL);
    /* USART1 (Serial1): its bytes to the driver, not to simavr's console, and no sleeping on polls */
    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('1'), &flags);
    flags &= ~(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('1'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('1'), UART_IRQ_OUTPUT), uart_hook, NULL);
    if (release_addr > avr->ramend) { fprintf(stderr, "harness: --release-addr beyond the data space\n"); return 2; }
    if (eeprom_file) {
        uint8_t image[1024];
        FILE *f = fopen(eeprom_file, "rb");
        if (!f) { fprintf(stderr, "harness: cannot read %s\n", eeprom_file); return 2; }
        const size_t n = fread(image, 1, sizeof image, f);
        fclose(f);
        /* simavr's EEPROM ioctls answer -1 when done (the value that lets other modules try), -2 when refused */
        avr_eeprom_desc_t d = {image, 0, (uint32_t)n};
        if (n && avr_ioctl(avr, AVR_IOCTL_EEPROM_SET, &d) == -2) { fprintf(stderr, "harness: EEPROM too small\n"); return 2; }
    }
    reset_registers();
    printf("ready %s %u\n", mcu, frequency);
    fflush(stdout);

    char line[512];
    int state = cpu_Running;
    while (fgets(line, sizeof line, stdin)) {
        if (!strncmp(line, "tick", 4)) {
            const uint64_t limit = avr->cycle + strtoull(line + 4, NULL, 10);
            sample_started = 0;
            int release = 0;
            avr_int_vector_t *v = NULL;                    /* the TWI's (the table is in registration order) */
            for (int k = 0; k < avr->interrupts.vector_count; k++)
                if (avr->interrupts.vector[k] && avr->interrupts.vector[k]->vector == TWI_VECTOR) v = avr->interrupts.vector[k];
            while (!sample_started && !release && avr->cycle < limit && state != cpu_Done && state != cpu_Crashed) {
                state = run_one();
                if (stall_at && avr->cycle >= stall_at && !(unstall_at && avr->cycle >= unstall_at)) {
                    /* a bus held low: the TWI never reports the end of a step, its interrupt never runs */
                    if (v && avr_is_interrupt_pending(avr, v)) { avr_clear_interrupt(avr, v); stalls++; }
                }
                if (release_addr && !released && avr->data[release_addr]) released = release = 1;
            }
            report(sample_started ? "sample" : release ? "release" : state == cpu_Crashed ? "crashed"
                   : state == cpu_Done ? "done" : "timeout");
        } else if (!strncmp(line, "imu", 3)) {
            int v[7];
            if (sscanf(line + 3, "%d %d %d %d %d %d %d", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]) != 7) {
                printf("error imu needs 7 words\n"); fflush(stdout); continue;
            }
            for (int i = 0; i < 7; i++) {
                sensors[2 * i] = (uint8_t)(((uint16_t)(int16_t)v[i]) >> 8);
                sensors[2 * i + 1] = (uint8_t)((uint16_t)(int16_t)v[i] & 0xFF);
            }
            printf("ok\n"); fflush(stdout);
        } else if (!strncmp(line, "regs", 4)) {
            printf("regs");
            for (int i = 0; i < 128; i++) printf(" %02x", regs[i]);
            printf("\n"); fflush(stdout);
        } else if (!strncmp(line, "data", 4)) {
            const unsigned long addr = strtoul(line + 4, NULL, 0);
            if (addr > avr->ramend) { printf("error data address\n"); fflush(stdout); continue; }
            printf("data %u\n", avr->data[addr]); fflush(stdout);
        } else if (!strncmp(line, "uart", 4)) {
            printf("uart %ld ", uart_dropped);
            for (size_t i = 0; i < uart_len; i++) printf("%02x", uart_out[i]);
            printf("\n"); fflush(stdout);
            uart_len = 0;
        } else if (!strncmp(line, "send", 4)) {
            const char *hex = line + 4;
            while (*hex == ' ') hex++;
            avr_irq_t *in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('1'), UART_IRQ_INPUT);
            int n = 0;
            unsigned int byte;
            while (sscanf(hex, "%2x", &byte) == 1) { avr_raise_irq(in, byte); hex += 2; n++; }
            printf("sent %d\n", n); fflush(stdout);
        } else if (!strncmp(line, "eeprom", 6)) {
            uint8_t image[1024];
            const unsigned long n = strtoul(line + 6, NULL, 10);
            avr_eeprom_desc_t d = {image, 0, (uint32_t)n};
            if (n == 0 || n > sizeof image || avr_ioctl(avr, AVR_IOCTL_EEPROM_GET, &d) == -2) {
                printf("error eeprom size\n"); fflush(stdout); continue;
            }
            printf("eeprom ");
            for (unsigned long i = 0; i < n; i++) printf("%02x", image[i]);
            printf("\n"); fflush(stdout);
        } else if (!strncmp(line, "profile", 7)) {
            print_profile();
        } else if (!strncmp(line, "quit", 4)) {
            break;
        } else {
            printf("error unknown command\n"); fflush(stdout);
        }
    }
    return 0;
}
