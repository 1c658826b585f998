/* Replays a recorded sequence of controller inputs through the steerfeel C ABI.
 *
 *   replay (VEHICLE | --calibration FILE.toml) STYLE INPUTS.csv
 *
 * VEHICLE is a preset (paper, paper-as-printed, rav4-2017) whose default calibration is used;
 * STYLE is 0 aggressive, 1 normal, 2 conservative. INPUTS.csv has a header line and one row per
 * 1 ms step with the seven inputs in SteerfeelInput order (the simulator's ecu_ columns):
 *   torsion_bar_torque_nm,steering_wheel_angle_rad,steering_wheel_rate_radps,column_angle_rad,
 *   speed_mps,lateral_accel_mps2,yaw_rate_radps
 * Prints one line per step: the assist command (Nm, %.17g, exact round trip), the call status and
 * the controller status. Exits non-zero with the library's error text on any failure. */
#include "steerfeel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) != 0) { fclose(f); return NULL; }
    long n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) { fclose(f); return NULL; }
    char *text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) { free(text); text = NULL; }
    if (text) text[n] = '\0';
    fclose(f);
    return text;
}

static int fail(const char *what, SteerfeelStatus status) {
    fprintf(stderr, "replay: %s: %s (%s)\n", what, steerfeel_status_description(status),
            steerfeel_last_error());
    return 1;
}

int main(int argc, char **argv) {
    if (argc != 4 && argc != 5) {
        fprintf(stderr, "usage: replay (VEHICLE | --calibration FILE.toml) STYLE INPUTS.csv\n");
        return 2;
    }
    int from_file = strcmp(argv[1], "--calibration") == 0;
    if (from_file != (argc == 5)) {
        fprintf(stderr, "usage: replay (VEHICLE | --calibration FILE.toml) STYLE INPUTS.csv\n");
        return 2;
    }
    uint32_t style = (uint32_t)strtoul(argv[argc - 2], NULL, 10);
    const char *inputs_path = argv[argc - 1];

    SteerfeelController *controller = NULL;
    SteerfeelStatus status;
    if (from_file) {
        char *toml = read_file(argv[2]);
        if (!toml) { fprintf(stderr, "replay: cannot read %s\n", argv[2]); return 1; }
        status = steerfeel_controller_new_from_toml(toml, style, &controller);
        free(toml);
    } else {
        status = steerfeel_controller_new_for_vehicle(argv[1], style, &controller);
    }
    if (status != STEERFEEL_STATUS_OK) return fail("create", status);

    FILE *in = fopen(inputs_path, "r");
    if (!in) { fprintf(stderr, "replay: cannot open %s\n", inputs_path); return 1; }
    char line[1024];
    if (!fgets(line, sizeof line, in)) { fprintf(stderr, "replay: empty input\n"); return 1; }

    SteerfeelInput input;
    memset(&input, 0, sizeof input);
    input.style = style;
    SteerfeelOutput output;
    while (fgets(line, sizeof line, in)) {
        int n = sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &input.torsion_bar_torque_nm,
                       &input.steering_wheel_angle_rad, &input.steering_wheel_rate_radps,
                       &input.column_angle_rad, &input.speed_mps, &input.lateral_accel_mps2,
                       &input.yaw_rate_radps);
        if (n != 7) { fprintf(stderr, "replay: bad row: %s", line); return 1; }
        status = steerfeel_controller_step(controller, &input, &output);
        /* INPUT_FAULT still writes a valid (ramping-to-zero) output. */
        if (status != STEERFEEL_STATUS_OK && status != STEERFEEL_STATUS_INPUT_FAULT)
            return fail("step", status);
        printf("%.17g,%u,%u\n", output.assist_command_nm, (unsigned)status,
               (unsigned)output.status);
    }
    fclose(in);

    status = steerfeel_controller_free(controller);
    if (status != STEERFEEL_STATUS_OK) return fail("free", status);
    /* A second free of the same handle is a status, not a crash. */
    if (steerfeel_controller_free(controller) != STEERFEEL_STATUS_INVALID_HANDLE) {
        fprintf(stderr, "replay: double free was not refused\n");
        return 1;
    }
    return 0;
}
