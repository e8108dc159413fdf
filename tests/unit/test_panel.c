/* SPDX-License-Identifier: MIT */
/*
 * The panel's logic (daemon/panel.h) over a fake GPIO table, a fake
 * backend and a fake clock, every call written to one log: the reset
 * pulse (its length, its settle time) before the backend is created; the
 * backlight off until the first frame is on screen, off before the
 * backend blanks, back only with the frame after an unblank, off at the
 * end; debounce against a reference that finds the bursts in the whole
 * edge sequence at once (random bursts, and the cases at the bound);
 * the idle timeout and what wakes it; blank and brightness refused when
 * nothing can do them; a failed start closing what it opened.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define RNG_SEED 0x9a7e11u
#include "../check.h"
#include "../rng.h"
#include "panel.h"

#define MS 1000000ull
#define S 1000000000ull

/* What happened, in order: "set reset 1", "sleep 10", "create", "blank 1" ... */
static char journal[64][48];
static int njournal;

static void note(const char *fmt, ...)
{
	va_list ap;

	if (njournal == 64)
		return;
	va_start(ap, fmt);
	vsnprintf(journal[njournal++], sizeof(journal[0]), fmt, ap);
	va_end(ap);
}

/* The index of the first entry equal to what, -1 when none. */
static int find(const char *what)
{
	for (int i = 0; i < njournal; i++) {
		if (strcmp(journal[i], what) == 0)
			return i;
	}
	return -1;
}

/* The fake GPIO lines. */
#define EDGES 256
struct gpio_line {
	char name[GPIO_SPEC_TEXT];
	bool active_low, input, open;
	bool value;
	struct {
		bool active;
		uint64_t t;
	} edges[EDGES];
	int nedges, next;
};

static struct gpio_line lines[16];
static int nlines, fail_open_at = -1;

static struct gpio_line *fake_open(const struct gpio_spec *s, bool value, bool input)
{
	struct gpio_line *l;

	if (nlines == fail_open_at || nlines == 16)
		return NULL;
	l = &lines[nlines++];
	memset(l, 0, sizeof(*l));
	snprintf(l->name, sizeof(l->name), "%s", s->line);
	l->active_low = s->active_low;
	l->input = input;
	l->open = true;
	l->value = value;
	note("open %s %d", l->name, value);
	return l;
}

static struct gpio_line *fake_open_output(const struct gpio_spec *s, bool value, const char *who)
{
	(void)who;
	return fake_open(s, value, false);
}

static struct gpio_line *fake_open_input(const struct gpio_spec *s, const char *who)
{
	(void)who;
	return fake_open(s, false, true);
}

static int fake_set(struct gpio_line *l, bool value)
{
	l->value = value;
	note("set %s %d", l->name, value);
	return 0;
}

static int fake_get(struct gpio_line *l)
{
	return l->value;
}

static int fake_fd(const struct gpio_line *l)
{
	return (int)(l - lines) + 100;
}

static int fake_read_event(struct gpio_line *l, bool *active, uint64_t *t)
{
	if (l->next == l->nedges)
		return 0;
	*active = l->edges[l->next].active;
	*t = l->edges[l->next].t;
	l->value = *active;
	l->next++;
	return 1;
}

static void fake_close(struct gpio_line *l)
{
	if (!l)
		return;
	l->open = false;
	note("close %s", l->name);
}

static const struct gpio_ops fake_gpio = {fake_open_output, fake_set, fake_open_input,
					  fake_get,	    fake_fd,  fake_read_event,
					  fake_close};

static int open_lines(void)
{
	int n = 0;

	for (int i = 0; i < nlines; i++)
		n += lines[i].open;
	return n;
}

/* The fake backend. */
struct backend {
	int dummy;
};
static struct backend the_backend;
static int brightness_given = -1;

static struct backend *fake_create(const char *args, const struct backend_listener *l)
{
	(void)l;
	note("create %s", args ? args : "");
	return &the_backend;
}

static int fake_blank(struct backend *b, bool blank)
{
	(void)b;
	note("blank %d", blank);
	return 0;
}

static int fake_brightness(struct backend *b, unsigned percent)
{
	(void)b;
	brightness_given = (int)percent;
	return 0;
}

static const struct backend_impl with_hooks = {.name = "fake",
					       .create = fake_create,
					       .blank = fake_blank,
					       .set_brightness = fake_brightness};
static const struct backend_impl without_hooks = {.name = "bare", .create = fake_create};

/* What the panel told its owner. */
static struct proto_input inputs[EDGES];
static int ninputs;
static struct proto_power powers[16];
static int npowers, redraws;

static void on_input(void *data, const struct proto_input *in)
{
	(void)data;
	if (ninputs < EDGES)
		inputs[ninputs++] = *in;
}

static void on_power(void *data, const struct proto_power *p)
{
	(void)data;
	if (npowers < 16)
		powers[npowers++] = *p;
	note("power %d", p->blanked);
}

static void on_redraw(void *data)
{
	(void)data;
	redraws++;
	note("redraw");
}

static void fake_sleep(uint64_t ns)
{
	note("sleep %llu", (unsigned long long)(ns / MS));
}

static const struct panel_env env = {&fake_gpio, fake_sleep, {on_input, on_power, on_redraw, NULL}};

static void reset_fakes(void)
{
	njournal = nlines = ninputs = npowers = redraws = 0;
	fail_open_at = brightness_given = -1;
}

static struct gpio_spec line_spec(const char *name, bool active_low)
{
	struct gpio_spec s = {"gpiochip0", "", active_low};

	snprintf(s.line, sizeof(s.line), "%s", name);
	return s;
}

static struct panel_config config_with(bool reset, uint32_t reset_ms, bool backlight)
{
	struct panel_config cfg = {0};

	cfg.has_reset = reset;
	cfg.reset = line_spec("rst", true);
	cfg.reset_ms = reset_ms;
	cfg.has_backlight = backlight;
	cfg.backlight = line_spec("bl", false);
	cfg.debounce_ms = 20;
	return cfg;
}

static struct gpio_line *line_named(const char *name)
{
	for (int i = 0; i < nlines; i++) {
		if (strcmp(lines[i].name, name) == 0)
			return &lines[i];
	}
	return NULL;
}

static void reset_pulse_comes_before_the_backend(void)
{
	static const char *const want[] = {"set rst 1", "sleep 25", "set rst 0", "sleep 120",
					   "create 64x64"};
	struct panel_config cfg = config_with(true, 25, true);
	struct panel *p;
	int at;

	reset_fakes();
	p = panel_create(&cfg, &env);
	CHECK(p, "create");
	if (!p)
		return;
	CHECK(find("open rst 0") >= 0, "the reset line is opened released");
	CHECK(line_named("rst") && line_named("rst")->active_low, "active-low did not reach GPIO");
	CHECK(find("create 64x64") < 0, "backend created before panel_open_display");
	at = find("set rst 1");
	panel_open_display(p, &with_hooks, "64x64", NULL);
	CHECK(at < 0, "reset asserted before the pulse");
	at = find("set rst 1");
	for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++)
		CHECK(at >= 0 && at + (int)i < njournal && strcmp(journal[at + i], want[i]) == 0,
		      "step %zu: '%s', want '%s'", i,
		      at >= 0 && at + (int)i < njournal ? journal[at + i] : "none", want[i]);
	CHECK(find("set bl 1") < 0, "backlight on before a frame");
	panel_destroy(p);
	CHECK(open_lines() == 0, "%d lines left open", open_lines());
}

static void no_reset_line_no_wait(void)
{
	struct panel_config cfg = config_with(false, 0, false);
	struct panel *p;

	reset_fakes();
	p = panel_create(&cfg, &env);
	CHECK(p, "create");
	panel_open_display(p, &with_hooks, NULL, NULL);
	CHECK(njournal == 1 && strcmp(journal[0], "create ") == 0, "'%s' first, %d entries",
	      njournal ? journal[0] : "", njournal);
	panel_destroy(p);
}

static void backlight_follows_frames_blanks_and_the_end(void)
{
	struct panel_config cfg = config_with(false, 0, true);
	struct panel *p;
	struct gpio_line *bl;
	int blank_at, off_at;

	reset_fakes();
	p = panel_create(&cfg, &env);
	CHECK(p, "create");
	if (!p)
		return;
	panel_open_display(p, &with_hooks, NULL, NULL);
	bl = line_named("bl");
	CHECK(bl && !bl->value, "backlight lit before a frame");
	panel_presented(p, 1 * S);
	CHECK(bl->value, "backlight dark after the first frame");
	CHECK(npowers == 0, "POWER without a change asked for");

	njournal = 0;
	CHECK(panel_blank(p, true, 2 * S) == 0, "blank");
	off_at = find("set bl 0");
	blank_at = find("blank 1");
	CHECK(off_at >= 0 && blank_at > off_at, "backlight off at %d, backend blanked at %d",
	      off_at, blank_at);
	CHECK(npowers == 1 && powers[0].blanked == 1 && powers[0].reason == PROTO_POWER_REQUEST,
	      "POWER after BLANK: %d", npowers);
	panel_presented(p, 3 * S);
	CHECK(!bl->value, "a frame while blanked lit the backlight");

	njournal = 0;
	CHECK(panel_blank(p, false, 4 * S) == 0, "unblank");
	CHECK(find("blank 0") >= 0 && redraws == 1, "unblank: backend %d, redraws %d",
	      find("blank 0"), redraws);
	CHECK(!bl->value, "backlight lit before the frame after the unblank");
	panel_presented(p, 5 * S);
	CHECK(bl->value, "backlight dark after the frame after the unblank");
	CHECK(find("set bl 1") > find("blank 0"), "backlight before the backend's unblank");

	njournal = 0;
	panel_destroy(p);
	off_at = find("set bl 0");
	CHECK(off_at >= 0 && off_at < find("close bl"), "backlight not turned off before release");
	CHECK(!bl->value && open_lines() == 0, "backlight %d, %d lines open at the end", bl->value,
	      open_lines());
}

/* The buttons' config: n buttons, debounce ms. */
static struct panel *button_panel(unsigned n, uint32_t debounce_ms, uint32_t idle_s)
{
	struct panel_config cfg = config_with(false, 0, true);
	struct panel *p;

	cfg.nbuttons = n;
	cfg.debounce_ms = debounce_ms;
	cfg.idle_timeout_s = idle_s;
	for (unsigned i = 0; i < n; i++) {
		snprintf(cfg.buttons[i].name, sizeof(cfg.buttons[i].name), "btn%u", i);
		cfg.buttons[i].line = line_spec(cfg.buttons[i].name, i % 2);
	}
	p = panel_create(&cfg, &env);
	if (p)
		panel_open_display(p, &with_hooks, NULL, NULL);
	return p;
}

/* Queue an edge on button line i (lines[1 + i]: the backlight is lines[0]). */
static void push_edge(unsigned i, bool active, uint64_t t)
{
	struct gpio_line *l = &lines[1 + i];

	if (l->nedges < EDGES) {
		l->edges[l->nedges].active = active;
		l->edges[l->nedges++].t = t;
	}
}

/*
 * Deliver the queued edges of button i one at a time, as the loop would:
 * the timer's deadline first when it falls before the edge; with
 * spurious, a tick at a random time before each edge too (the timer
 * armed for another button, or for the idle timeout).
 */
static void deliver_ticking(struct panel *p, unsigned i, bool spurious)
{
	struct gpio_line *l = &lines[1 + i];
	uint64_t prev = 0;

	while (l->next < l->nedges) {
		uint64_t t = l->edges[l->next].t, dl = panel_deadline(p);
		int stop = l->next + 1;

		if (spurious && prev && t > prev)
			panel_tick(p, prev + (uint64_t)(rnd() * (double)(t - prev)));
		dl = panel_deadline(p);
		if (dl <= t)
			panel_tick(p, dl);
		prev = t;
		/* one edge a read: cut the queue after it for now */
		int saved = l->nedges;

		l->nedges = stop;
		panel_button_ready(p, i, t);
		l->nedges = saved;
	}
}

static void deliver(struct panel *p, unsigned i)
{
	deliver_ticking(p, i, false);
}

static void short_bursts_report_nothing(void)
{
	struct panel *p;

	reset_fakes();
	p = button_panel(1, 20, 0);
	CHECK(p, "create");
	if (!p)
		return;
	/* five edges 3 ms apart, ending released: a bounce */
	for (int k = 0; k < 6; k++)
		push_edge(0, k % 2 == 0, 100 * MS + (uint64_t)k * 3 * MS);
	deliver(p, 0);
	CHECK(panel_deadline(p) == 115 * MS + 20 * MS, "deadline %llu",
	      (unsigned long long)panel_deadline(p));
	panel_tick(p, 10 * S);
	CHECK(ninputs == 0, "%d events from a bounce", ninputs);
	/* a press released after 19 ms: shorter than the debounce */
	push_edge(0, true, 20 * S);
	push_edge(0, false, 20 * S + 19 * MS);
	deliver(p, 0);
	panel_tick(p, 30 * S);
	CHECK(ninputs == 0, "%d events from a 19 ms press", ninputs);
	CHECK(panel_deadline(p) == UINT64_MAX, "deadline left after the bursts");
	panel_destroy(p);
}

static void a_held_press_reports_once_with_its_first_edge(void)
{
	struct panel *p;

	reset_fakes();
	p = button_panel(2, 20, 0);
	CHECK(p, "create");
	if (!p)
		return;
	/* pressed at 1 s, bouncing for 4 ms, then held */
	push_edge(1, true, 1 * S);
	push_edge(1, false, 1 * S + 1 * MS);
	push_edge(1, true, 1 * S + 4 * MS);
	deliver(p, 1);
	panel_tick(p, 1 * S + 24 * MS - 1);
	CHECK(ninputs == 0, "reported before the state held 20 ms");
	CHECK(panel_deadline(p) == 1 * S + 24 * MS, "deadline %llu",
	      (unsigned long long)panel_deadline(p));
	panel_tick(p, 1 * S + 24 * MS);
	panel_tick(p, 5 * S);
	CHECK(ninputs == 1, "%d events for one press", ninputs);
	CHECK(inputs[0].button == 1 && inputs[0].pressed == 1 && inputs[0].time_ns == 1 * S &&
		      strcmp(inputs[0].name, "btn1") == 0,
	      "event {%u, %u, %llu, %s}", inputs[0].button, inputs[0].pressed,
	      (unsigned long long)inputs[0].time_ns, inputs[0].name);
	/* released with a bounce */
	push_edge(1, false, 6 * S);
	push_edge(1, true, 6 * S + 2 * MS);
	push_edge(1, false, 6 * S + 3 * MS);
	deliver(p, 1);
	panel_tick(p, 7 * S);
	CHECK(ninputs == 2 && inputs[1].pressed == 0 && inputs[1].time_ns == 6 * S,
	      "release: %d events, last {%u, %llu}", ninputs, inputs[ninputs - 1].pressed,
	      (unsigned long long)inputs[ninputs - 1].time_ns);
	panel_destroy(p);
}

/* The kernel's edge queue overflowed and the last edge was lost: the line's value decides. */
static void a_lost_last_edge_is_read_from_the_line(void)
{
	struct panel *p;

	reset_fakes();
	p = button_panel(1, 20, 0);
	CHECK(p, "create");
	if (!p)
		return;
	push_edge(0, true, 1 * S);
	push_edge(0, false, 1 * S + 2 * MS);
	deliver(p, 0);
	lines[1].value = true; /* pressed, with no edge to say so */
	panel_tick(p, 2 * S);
	CHECK(ninputs == 1 && inputs[0].pressed == 1 && inputs[0].time_ns == 1 * S,
	      "%d events, first {%u, %llu}", ninputs, ninputs ? inputs[0].pressed : 9,
	      ninputs ? (unsigned long long)inputs[0].time_ns : 0ull);
	panel_destroy(p);
}

/* An edge stamped on another clock (CLOCK_REALTIME before Linux 5.7) gets the time it was read. */
static void an_edge_off_the_clock_gets_its_read_time(void)
{
	struct panel *p;

	reset_fakes();
	p = button_panel(1, 20, 0);
	CHECK(p, "create");
	if (!p)
		return;
	push_edge(0, true, 1700000000ull * S);
	panel_button_ready(p, 0, 50 * S);
	CHECK(panel_deadline(p) == 50 * S + 20 * MS, "deadline %llu",
	      (unsigned long long)panel_deadline(p));
	panel_tick(p, 50 * S + 20 * MS);
	CHECK(ninputs == 1 && inputs[0].time_ns == 50 * S, "%d events, time %llu", ninputs,
	      ninputs ? (unsigned long long)inputs[0].time_ns : 0ull);
	/* one 9 s old is kept */
	push_edge(0, false, 51 * S);
	panel_button_ready(p, 0, 60 * S);
	panel_tick(p, 61 * S);
	CHECK(ninputs == 2 && inputs[1].time_ns == 51 * S, "time %llu",
	      ninputs > 1 ? (unsigned long long)inputs[1].time_ns : 0ull);
	panel_destroy(p);
}

/*
 * The reference: split the whole edge sequence into bursts (edges less
 * than debounce apart), and report each burst whose last value differs
 * from the state before it, at its first edge's time.
 */
struct ref_event {
	bool pressed;
	uint64_t t;
};

static int reference(const struct gpio_line *l, uint64_t debounce, struct ref_event *out)
{
	bool state = false;
	int n = 0;

	for (int i = 0; i < l->nedges;) {
		int j = i;

		while (j + 1 < l->nedges && l->edges[j + 1].t - l->edges[j].t < debounce)
			j++;
		if (l->edges[j].active != state) {
			state = l->edges[j].active;
			out[n++] = (struct ref_event){state, l->edges[i].t};
		}
		i = j + 1;
	}
	return n;
}

static void random_bursts_match_the_reference(void)
{
	static struct ref_event want[EDGES];
	int worst = 0;

	for (int round = 0; round < 300; round++) {
		uint64_t debounce = (uint64_t)rnd_int(1, 50) * MS, t = S;
		bool level = false;
		struct panel *p;
		int n;

		reset_fakes();
		p = button_panel(1, (uint32_t)(debounce / MS), 0);
		if (!p)
			break;
		for (int k = 0; k < EDGES; k++) {
			/* gaps around the debounce, never equal to it */
			uint64_t gap = (uint64_t)rnd_int(1, 3 * (int)(debounce / 1000));

			if (gap * 1000 == debounce)
				gap++;
			t += gap * 1000;
			level = rnd_int(0, 3) ? !level : level; /* now and then a repeated value */
			push_edge(0, level, t);
		}
		deliver_ticking(p, 0, round % 2);
		panel_tick(p, t + debounce);
		n = reference(&lines[1], debounce, want);
		CHECK(ninputs == n, "round %d: %d events, the reference %d", round, ninputs, n);
		for (int k = 0; k < n && k < ninputs; k++) {
			if ((inputs[k].pressed != want[k].pressed ||
			     inputs[k].time_ns != want[k].t) &&
			    worst++ < 3)
				CHECK(0, "round %d event %d: {%u, %llu}, want {%d, %llu}", round, k,
				      inputs[k].pressed, (unsigned long long)inputs[k].time_ns,
				      want[k].pressed, (unsigned long long)want[k].t);
		}
		for (int k = 1; k < ninputs; k++)
			CHECK(inputs[k].pressed != inputs[k - 1].pressed,
			      "round %d: twice the same", round);
		panel_destroy(p);
	}
	CHECK(worst == 0, "%d mismatches", worst);
}

static void idle_timeout_blanks_and_wakes(void)
{
	struct panel *p;
	struct gpio_line *bl;

	reset_fakes();
	p = button_panel(1, 20, 5);
	CHECK(p, "create");
	if (!p)
		return;
	bl = line_named("bl");
	CHECK(panel_deadline(p) == UINT64_MAX, "the idle timeout runs before the first frame");
	panel_presented(p, 10 * S);
	CHECK(panel_deadline(p) == 15 * S, "idle deadline %llu",
	      (unsigned long long)panel_deadline(p));
	panel_presented(p, 12 * S);
	CHECK(panel_deadline(p) == 17 * S, "a frame did not restart the timeout");
	panel_tick(p, 17 * S - 1);
	CHECK(npowers == 0 && bl->value, "blanked early");
	panel_tick(p, 17 * S);
	CHECK(npowers == 1 && powers[0].blanked == 1 && powers[0].reason == PROTO_POWER_IDLE,
	      "idle: %d POWER, reason %u", npowers, npowers ? powers[0].reason : 99);
	CHECK(!bl->value && find("blank 1") >= 0, "idle: backlight %d", bl->value);
	CHECK(panel_deadline(p) == UINT64_MAX, "a deadline while blanked");
	/* a press wakes it, and is reported */
	push_edge(0, true, 30 * S);
	deliver(p, 0);
	panel_tick(p, 30 * S + 20 * MS);
	CHECK(ninputs == 1 && inputs[0].pressed, "the waking press: %d events", ninputs);
	CHECK(npowers == 2 && powers[1].blanked == 0 && powers[1].reason == PROTO_POWER_WAKE,
	      "wake: %d POWER, reason %u", npowers, npowers > 1 ? powers[1].reason : 99);
	CHECK(!bl->value && redraws == 1, "woken: lit %d before a frame, %d redraws", bl->value,
	      redraws);
	panel_presented(p, 31 * S);
	CHECK(bl->value, "dark after the frame that followed the wake");
	/* a release is no activity: the timeout runs from the press */
	push_edge(0, false, 32 * S);
	deliver(p, 0);
	panel_tick(p, 32 * S + 20 * MS);
	CHECK(panel_deadline(p) == 36 * S, "deadline %llu after the release",
	      (unsigned long long)panel_deadline(p));
	/* blanked by a request, a frame does not wake it */
	panel_blank(p, true, 33 * S);
	panel_presented(p, 34 * S);
	CHECK(npowers == 3 && powers[2].reason == PROTO_POWER_REQUEST && !bl->value,
	      "a frame woke a requested blank: %d POWER", npowers);
	/* idle, then a frame wakes it */
	panel_blank(p, false, 40 * S);
	panel_presented(p, 40 * S);
	panel_tick(p, 45 * S);
	CHECK(npowers == 5 && powers[4].reason == PROTO_POWER_IDLE, "second idle: %d", npowers);
	panel_presented(p, 50 * S);
	CHECK(npowers == 6 && powers[5].reason == PROTO_POWER_WAKE && powers[5].blanked == 0,
	      "a frame did not wake it: %d", npowers);
	panel_destroy(p);
}

static void blank_and_brightness_need_something_to_do_them(void)
{
	struct panel_config cfg = config_with(false, 0, false);
	struct panel *p;

	reset_fakes();
	p = panel_create(&cfg, &env);
	CHECK(p, "create");
	if (!p)
		return;
	panel_open_display(p, &without_hooks, NULL, NULL);
	CHECK(panel_blank(p, true, S) == -ENOTSUP, "blank with nothing to do it");
	CHECK(panel_set_brightness(p, 50) == -ENOTSUP, "brightness with nothing to do it");
	CHECK(panel_power(p, 0).brightness == PROTO_BRIGHTNESS_NONE, "brightness reported");
	CHECK(npowers == 0, "POWER for refused requests");
	panel_destroy(p);

	reset_fakes();
	p = panel_create(&cfg, &env);
	panel_open_display(p, &with_hooks, NULL, NULL);
	CHECK(panel_set_brightness(p, 37) == 0 && brightness_given == 37, "backend hook given %d",
	      brightness_given);
	CHECK(npowers == 1 && powers[0].brightness == 37, "POWER brightness %u",
	      npowers ? powers[0].brightness : 0);
	CHECK(panel_blank(p, true, S) == 0 && find("blank 1") >= 0, "blank by the backend alone");
	panel_destroy(p);
}

static void a_failed_start_closes_what_it_opened(void)
{
	struct panel_config cfg = config_with(true, 10, true);
	struct panel *p;

	cfg.nbuttons = 3;
	for (unsigned i = 0; i < 3; i++) {
		snprintf(cfg.buttons[i].name, sizeof(cfg.buttons[i].name), "b%u", i);
		cfg.buttons[i].line = line_spec(cfg.buttons[i].name, false);
	}
	for (int at = 0; at < 5; at++) {
		reset_fakes();
		fail_open_at = at;
		p = panel_create(&cfg, &env);
		CHECK(!p, "created with line %d missing", at);
		CHECK(open_lines() == 0, "line %d missing: %d left open", at, open_lines());
		panel_destroy(p);
	}
	reset_fakes();
	{
		struct panel_env none = env;

		none.gpio = NULL;
		CHECK(!panel_create(&cfg, &none), "lines without GPIO support");
		cfg = config_with(false, 0, false);
		p = panel_create(&cfg, &none);
		CHECK(p, "no lines need no GPIO support");
		panel_destroy(p);
	}
}

int main(void)
{
	RUN(reset_pulse_comes_before_the_backend);
	RUN(no_reset_line_no_wait);
	RUN(backlight_follows_frames_blanks_and_the_end);
	RUN(short_bursts_report_nothing);
	RUN(a_held_press_reports_once_with_its_first_edge);
	RUN(a_lost_last_edge_is_read_from_the_line);
	RUN(an_edge_off_the_clock_gets_its_read_time);
	RUN(random_bursts_match_the_reference);
	RUN(idle_timeout_blanks_and_wakes);
	RUN(blank_and_brightness_need_something_to_do_them);
	RUN(a_failed_start_closes_what_it_opened);
	return check_done();
}
