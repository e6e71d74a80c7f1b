# The truck HiL example (README "C"): main.c against the generated truck and the C runtime.
#   make                  build $(BUILD)/truck_hil
#   make run              60 s step steer at 80 km/h, clock_nanosleep deadlines, CSV
#   make run ARGS=--busy  the same with a busy-wait loop
ROOT ?= ../..
BUILD ?= build
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2
ARGS ?=
GENERATED := $(ROOT)/generated/c
RUNTIME := $(ROOT)/vdyn-runtime/c
SOURCES := main.c $(GENERATED)/truck.c $(sort $(wildcard $(RUNTIME)/*.c))
HEADERS := $(GENERATED)/truck.h $(wildcard $(RUNTIME)/*.h)

$(BUILD)/truck_hil: $(SOURCES) $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(CFLAGS) -I$(GENERATED) -I$(RUNTIME) $(SOURCES) -lm -o $@

run: $(BUILD)/truck_hil
	$(BUILD)/truck_hil --seconds 60 --csv $(BUILD)/truck_step_steer.csv $(ARGS)

clean:
	rm -rf $(BUILD)

.PHONY: run clean
