# The truck HiL example (README "C"): main.c against the generated truck and the C runtime.
#   make                  build $(BUILD)/truck_hil and $(BUILD)/host_jitter
#   make run              60 s step steer at 80 km/h, clock_nanosleep deadlines, CSV
#   make run ARGS=--busy  the same with a busy-wait loop
#   make jitter           60 s of the same loop without the model (host_jitter.c): how much
#                         of the CPU this host takes away (the floor under truck_hil's max)
ROOT ?= ../..
BUILD ?= build
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2
ARGS ?=
GENERATED := $(ROOT)/generated/c
RUNTIME := $(ROOT)/vdyn-runtime/c
SOURCES := main.c $(GENERATED)/truck.c $(GENERATED)/truck_data.c $(sort $(wildcard $(RUNTIME)/*.c))
HEADERS := fixed_period.h $(GENERATED)/truck.h $(wildcard $(RUNTIME)/*.h)

all: $(BUILD)/truck_hil $(BUILD)/host_jitter

$(BUILD)/truck_hil: $(SOURCES) $(HEADERS)
	mkdir -p $(BUILD)
	$(CC) $(CFLAGS) -I$(GENERATED) -I$(RUNTIME) $(SOURCES) -lm -o $@

$(BUILD)/host_jitter: host_jitter.c fixed_period.h
	mkdir -p $(BUILD)
	$(CC) $(CFLAGS) host_jitter.c -o $@

run: $(BUILD)/truck_hil
	$(BUILD)/truck_hil --seconds 60 --csv $(BUILD)/truck_step_steer.csv $(ARGS)

jitter: $(BUILD)/host_jitter
	$(BUILD)/host_jitter --seconds 60 $(ARGS)

clean:
	rm -rf $(BUILD)

.PHONY: all run jitter clean
