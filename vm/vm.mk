# SPDX-License-Identifier: MIT
# The VM suite (make check-vm, as root): real kernel display drivers in a
# QEMU/TCG guest booted from an initramfs with a Debian 6.12 kernel. Also
# the host-side unit test of the fbdev format logic, which joins make check.
VM_DIR    := $(B)/vm
VM_OBJ    := $(addprefix $(B)/daemon/,backend.o backends/mem.o backends/drm.o \
		backends/fbdev.o backends/fbdev_format.o backends/spec.o convert.o damage.o log.o \
		$(if $(HAVE_GUD),backends/gud.o backends/gud_device.o backends/gud_flush.o))
VM_TOOLS  := $(VM_DIR)/probe $(VM_DIR)/present $(VM_DIR)/session $(VM_DIR)/holdmaster \
		$(VM_DIR)/vmbench $(VM_DIR)/gudemu $(VM_DIR)/gudprobe

# gpio-sim's lines from the guest: the watcher and the pull driver (static,
# like probe), the libgpiod probe.
VM_TOOLS  += $(VM_DIR)/gpiowatch $(VM_DIR)/gpiodrive $(VM_DIR)/gpioprobe

$(VM_DIR)/gpiowatch $(VM_DIR)/gpiodrive: $(VM_DIR)/%: vm/%.c
	@mkdir -p $(dir $@)
	$(CC) $(WARN) -D_GNU_SOURCE -Idaemon -O2 -static -o $@ $<

$(VM_DIR)/gpiowatch: daemon/backends/mem_format.h

$(VM_DIR)/gpioprobe: $(B)/vm/gpioprobe.o
	$(CC) $(LDFLAGS) -o $@ $^ $(shell $(PKG_CONFIG) --libs libgpiod)

$(B)/vm/gpioprobe.o: CPPFLAGS += $(shell $(PKG_CONFIG) --cflags libgpiod)

$(B)/tests/test_fbdev_format: $(B)/daemon/backends/fbdev_format.o $(B)/daemon/convert.o

# Static (so never sanitized), independent of everything else of the project.
$(VM_DIR)/probe: vm/probe.c
	@mkdir -p $(dir $@)
	$(CC) $(WARN) -O2 -static -o $@ $<

$(VM_DIR)/present: $(B)/vm/present.o $(VM_OBJ) $(PROTO_LIB)
	$(CC) $(LDFLAGS) -o $@ $^ $(DAEMON_LIBS)

$(B)/vm/present.o: CPPFLAGS += $(DAEMON_CPPFLAGS)

$(VM_DIR)/session: $(B)/vm/session.o $(CLIENT_A)
	$(CC) $(LDFLAGS) -o $@ $^

$(VM_DIR)/holdmaster: $(B)/vm/holdmaster.o
	$(CC) $(LDFLAGS) -o $@ $^ $(DAEMON_LIBS)

$(B)/vm/holdmaster.o: CPPFLAGS += $(DAEMON_CPPFLAGS)

$(VM_DIR)/vmbench: $(B)/bench/vm/vmbench.o $(CLIENT_A)
	$(CC) $(LDFLAGS) -o $@ $^

# The GUD display emulator (FunctionFS, in the guest) and a hand-written
# libusb host that proves it; linked dynamically, as libusb needs libudev.
VM_USB_CFLAGS = $(shell $(PKG_CONFIG) --cflags libusb-1.0 liblz4)
$(B)/vm/gudemu.o $(B)/vm/gudprobe.o: CPPFLAGS += $(VM_USB_CFLAGS)

$(VM_DIR)/gudemu: $(B)/vm/gudemu.o
	$(CC) $(LDFLAGS) -o $@ $^ -llz4 -lpthread

$(VM_DIR)/gudprobe: $(B)/vm/gudprobe.o
	$(CC) $(LDFLAGS) -o $@ $^ $(shell $(PKG_CONFIG) --libs libusb-1.0 liblz4)

.PHONY: check-vm check-vm-valgrind bench-vm vm-initrd
CI_SUITES += check-vm

# The kernel's release is written beside the initramfs built for it.
vm-initrd: $(VM_TOOLS) $(B)/rasterd $(B)/rasterctl
	@kver=$$(vm/kernel.sh $(VM_DIR)) && echo $$kver > $(VM_DIR)/kver && \
	gpiosim=$$(vm/gpio-sim.sh $(VM_DIR) $$kver) && \
	vm/initramfs.sh $(VM_DIR)/initrd.cpio.gz $$kver $(VM_TOOLS) $(B)/rasterd $(B)/rasterctl \
		bench/vm/bench.sh $$gpiosim

check-vm: vm-initrd
	python3 vm/check.py $(B) $(VM_DIR)/vmlinux-$$(cat $(VM_DIR)/kver) $(VM_DIR)/initrd.cpio.gz

# make check-vm-valgrind: memcheck in the guest (about a minute), a suite of its own.
CI_SUITES += check-vm-valgrind
check-vm-valgrind: vm-initrd
	vm/valgrind-cpio.sh $(VM_DIR)/valgrind.cpio.gz
	cat $(VM_DIR)/initrd.cpio.gz $(VM_DIR)/valgrind.cpio.gz > $(VM_DIR)/initrd-valgrind.cpio.gz
	python3 vm/check.py $(B) $(VM_DIR)/vmlinux-$$(cat $(VM_DIR)/kver) \
		$(VM_DIR)/initrd-valgrind.cpio.gz valgrind

# RGB565 dithering against the 8-bit frame, on the host.
$(B)/bench/dither: $(B)/bench/vm/dither.o $(B)/daemon/convert.o
	$(CC) $(LDFLAGS) -o $@ $^ -lm

# make bench-vm: bench/vm/run.py's table and the dithering one in $(B)/bench/vm.txt.
bench-vm: vm-initrd $(B)/bench/dither
	python3 bench/vm/run.py $(B) $(VM_DIR)/vmlinux-$$(cat $(VM_DIR)/kver) \
		$(VM_DIR)/initrd.cpio.gz $(B)/bench/vm.txt
	$(B)/bench/dither | tee -a $(B)/bench/vm.txt
