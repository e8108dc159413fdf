/* SPDX-License-Identifier: MIT */
/*
 * librasterd against the real daemon, checked on the front page: lines,
 * multi-contour polygons under both fill rules and wide strokes against the
 * oracle, and shapes from far off the display drawn through the double
 * calls where their doubles say; three clients' layers composed in z order with SRC_OVER computed
 * here from the premultiplied formula; a frame that cannot reach the screen
 * timing out in rd_wait_presented(); PRESENTED events taken from a poll()
 * loop with rd_fd() and rd_dispatch(); unpresented drawing never shown.
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"
#include "oracle.h"
#include "rasterd.h"

#define W 160
#define H 120

static struct daemon d;

/* A connection whose layer is the whole display, cleared to black for white drawing. */
static struct rd_conn *canvas(enum rd_aa aa)
{
	struct rd_conn *c = NULL;

	CHECK(rd_connect(d.socket, &c) == 0, "connect");
	if (!c)
		return NULL;
	rd_clear(c, 0xff000000);
	rd_set_color(c, 0xffffffff);
	rd_set_aa(c, aa, 0);
	return c;
}

/* Present, wait until it is shown and read the front page: true on success. */
static bool show(struct rd_conn *c, struct front *f)
{
	int64_t frame = rd_present(c);

	memset(f, 0, sizeof(*f));
	return frame > 0 && rd_wait_presented(c, (uint32_t)frame, HARNESS_TIMEOUT_MS) == 0 &&
	       front_read(&d, f) == 0;
}

/* Largest channel difference (1/255) of white-on-black f from coverage img. */
static double worst_vs_coverage(const struct front *f, const struct oracle_image *img)
{
	double worst = 0;

	for (int i = 0; f->xrgb && i < W * H; i++) {
		for (int s = 0; s < 24; s += 8)
			worst = fmax(worst, fabs((f->xrgb[i] >> s & 0xff) - img->cov[i] * 255));
	}
	return f->xrgb ? worst : 255;
}

/* Pixels of white-on-black f that are not what the mask says (ambiguous: either). */
static int mask_mismatches(const struct front *f, const struct oracle_mask *m)
{
	int bad = 0;

	for (int i = 0; f->xrgb && i < W * H; i++) {
		bool on = f->xrgb[i] == 0xffffff, off = f->xrgb[i] == 0;

		bad += m->v[i] == ORACLE_IN ? !on : m->v[i] == ORACLE_OUT ? !off : !on && !off;
	}
	return f->xrgb ? bad : W * H;
}

static struct oracle_pt *to_oracle(const struct rd_point *p, uint32_t n)
{
	struct oracle_pt *o = calloc(n, sizeof(*o));

	for (uint32_t i = 0; o && i < n; i++)
		o[i] = (struct oracle_pt){p[i].x, p[i].y};
	return o;
}

static uint32_t total(const uint32_t *counts, uint32_t n)
{
	uint32_t t = 0;

	for (uint32_t i = 0; i < n; i++)
		t += counts[i];
	return t;
}

/* An outer contour, a hole wound the other way, an island in the hole: windings 0 and 1 only. */
static const struct rd_point holed[] = {
	{10.25f, 8.5f},	  {150.5f, 12.75f},  {140.125f, 110.5f}, {18.75f, 100.25f},
	{50.5f, 40.25f},  {60.75f, 80.5f},   {110.25f, 75.125f}, {100.5f, 35.75f},
	{70.375f, 50.5f}, {90.625f, 49.25f}, {80.5f, 68.875f},
};
static const uint32_t holed_counts[] = {4, 4, 3};

/* Two overlapping rectangles wound alike and a pentagram: windings 0 to 3. */
static struct rd_point tangled[13];
static const uint32_t tangled_counts[] = {4, 4, 5};

static void make_tangled(void)
{
	static const struct rd_point rects[8] = {
		{5.5f, 5.25f},	{70.75f, 5.25f}, {70.75f, 60.5f}, {5.5f, 60.5f},
		{40.25f, 30.5f}, {120.5f, 30.5f}, {120.5f, 110.75f}, {40.25f, 110.75f},
	};

	memcpy(tangled, rects, sizeof(rects));
	for (int k = 0; k < 5; k++) {
		double a = -M_PI / 2 + k * 4 * M_PI / 5;

		tangled[8 + k] = (struct rd_point){(float)(95 + 52 * cos(a)), (float)(60 + 52 * sin(a))};
	}
}

/*
 * Exact AA polygons of several contours under both rules: the holed shape
 * against the exact area (which is the same for both rules there), the
 * tangled one against the sampled oracle (up to 1/256 more per crossing edge).
 */
static void aa_polygons_match_the_oracle(void)
{
	struct oracle_pt *oh = to_oracle(holed, total(holed_counts, 3));
	struct oracle_pt *ot = to_oracle(tangled, total(tangled_counts, 3));
	struct oracle_image *img = oracle_image_create(W, H);

	CHECK(oh && ot && img, "setup");
	for (int rule = RD_FILL_NONZERO; oh && ot && img && rule <= RD_FILL_EVEN_ODD; rule++) {
		enum oracle_rule orule = rule == RD_FILL_NONZERO ? ORACLE_NONZERO : ORACLE_EVEN_ODD;
		struct rd_conn *c = canvas(RD_AA_EXACT);
		struct front f;

		if (!c)
			break;
		rd_set_fill_rule(c, (enum rd_fill_rule)rule);
		rd_polygon(c, holed, holed_counts, 3);
		CHECK(show(c, &f), "rule %d: holed shown", rule);
		CHECK(oracle_area(img, oh, holed_counts, 3) == 0, "oracle");
		CHECK(worst_vs_coverage(&f, img) <= 1.5, "rule %d: holed polygon %.2f/255 off",
		      rule, worst_vs_coverage(&f, img));
		front_free(&f);
		rd_clear(c, 0xff000000);
		rd_polygon(c, tangled, tangled_counts, 3);
		CHECK(show(c, &f), "rule %d: tangled shown", rule);
		CHECK(oracle_sample(img, ot, tangled_counts, 3, orule, ORACLE_SAMPLES) == 0, "oracle");
		CHECK(worst_vs_coverage(&f, img) <= 2.0, "rule %d: tangled polygons %.2f/255 off",
		      rule, worst_vs_coverage(&f, img));
		CHECK(rd_sync(c, NULL) == 0, "rule %d: a request was refused", rule);
		front_free(&f);
		rd_disconnect(c);
	}
	oracle_image_destroy(img);
	free(oh);
	free(ot);
}

/*
 * Shapes drawn from far off the display, at values float32 cannot hold, with
 * one edge crossing the display: a triangle whose other edges lie ~1e7 or
 * ~1e15 px away, or a line between two such ends. Slopes are +-1, so the
 * part of a line near the display is exact in double (below).
 */
struct far_shape {
	const char *name;
	bool line;
	struct rd_dpoint p[3]; /* the triangle, or the line's ends */
};

static const struct far_shape far_shapes[] = {
	/* y < x + 20.75; float32 rounds it to a line 0.25 px higher mid-display */
	{"polygon at 1e7 + 0.5",
	 false,
	 {{-10000000.5, -9999979.75}, {10000000.5, 10000021.25}, {10000000.5, -10000000.5}}},
	/* x + y > 100.375; float32 makes it x + y > 0 */
	{"polygon at 1e15",
	 false,
	 {{-1e15, 1e15 + 100.375}, {1e15, -1e15 + 100.375}, {1e15, 1e15}}},
	/* y = x + 41; float32 makes it y = x + 40 */
	{"line at 1e7 + 0.5", true, {{-10000000.5, -9999959.5}, {10000001.5, 10000042.5}}},
	/* x + y = 140.625; float32 makes it x + y = 0 */
	{"line at 1e15", true, {{-1e15, 1e15 + 140.625}, {1e15, -1e15 + 140.625}}},
};

/* y of the line through a, b at x: exact here, every term a multiple of 1/8 below 2^53. */
static double line_y(struct rd_dpoint a, struct rd_dpoint b, double x)
{
	return a.y + (x - a.x) * ((b.y - a.y) / (b.x - a.x));
}

/* The exact coverage of s: a 1 px wide hairline is its rectangle, cut 10 px off the display. */
static int far_oracle(struct oracle_image *img, const struct far_shape *s)
{
	struct oracle_pt o[4];
	uint32_t n = 3;

	for (uint32_t i = 0; !s->line && i < n; i++)
		o[i] = (struct oracle_pt){s->p[i].x, s->p[i].y};
	if (s->line) {
		double x0 = -10, x1 = W + 10, y0 = line_y(s->p[0], s->p[1], x0);
		double y1 = line_y(s->p[0], s->p[1], x1), len = hypot(x1 - x0, y1 - y0);
		double nx = -(y1 - y0) / len / 2, ny = (x1 - x0) / len / 2;

		o[0] = (struct oracle_pt){x0 + nx, y0 + ny};
		o[1] = (struct oracle_pt){x1 + nx, y1 + ny};
		o[2] = (struct oracle_pt){x1 - nx, y1 - ny};
		o[3] = (struct oracle_pt){x0 - nx, y0 - ny};
		n = 4;
	}
	return oracle_area(img, o, &n, 1);
}

/* Draw s through the double calls, or the float ones with its values narrowed. */
static void far_draw(struct rd_conn *c, const struct far_shape *s, bool f64)
{
	struct rd_point p[3];
	uint32_t three = 3;

	for (int i = 0; i < 3; i++)
		p[i] = (struct rd_point){(float)s->p[i].x, (float)s->p[i].y};
	if (s->line && f64)
		rd_line_d(c, s->p[0].x, s->p[0].y, s->p[1].x, s->p[1].y);
	else if (s->line)
		rd_line(c, p[0].x, p[0].y, p[1].x, p[1].y);
	else if (f64)
		rd_polygon_d(c, s->p, &three, 1);
	else
		rd_polygon(c, p, &three, 1);
}

/* Largest error (1/255) of s drawn in float64 or float32 against its exact coverage. */
static double far_error(const struct far_shape *s, bool f64, struct oracle_image *img)
{
	struct rd_conn *c = canvas(RD_AA_EXACT);
	struct front f = {0};
	double worst = 255;

	if (!c)
		return worst;
	far_draw(c, s, f64);
	CHECK(show(c, &f) && rd_sync(c, NULL) == 0, "%s: not shown", s->name);
	CHECK(far_oracle(img, s) == 0, "%s: oracle", s->name);
	worst = worst_vs_coverage(&f, img);
	front_free(&f);
	rd_disconnect(c);
	return worst;
}

/*
 * Through the double calls, vertices at +-1e7 + 0.5 and +-1e15 with
 * fractions float32 cannot hold are drawn where they are: within 1.5/255 of
 * the exact coverage of the same doubles. Their float32 narrowing moves
 * the edges (a quarter pixel to the whole display), which this measure sees.
 */
static void far_coordinates_are_drawn_as_given(void)
{
	struct oracle_image *img = oracle_image_create(W, H);

	CHECK(img, "setup");
	for (size_t i = 0; img && i < sizeof(far_shapes) / sizeof(far_shapes[0]); i++) {
		const struct far_shape *s = &far_shapes[i];
		double e64 = far_error(s, true, img), e32 = far_error(s, false, img);

		printf("#   %s: float64 %.2f/255, float32 %.2f/255 off the exact coverage\n",
		       s->name, e64, e32);
		CHECK(e64 <= 1.5, "%s: float64 %.2f/255 off", s->name, e64);
		CHECK(e32 > 1.5, "%s: float32 only %.2f/255 off: the shape does not tell", s->name,
		      e32);
	}
	oracle_image_destroy(img);
}

/* Aliased fills: every pixel whose centre is inside under the rule, no other. */
static void aliased_polygons_set_pixel_centres(void)
{
	struct oracle_pt *ot = to_oracle(tangled, total(tangled_counts, 3));
	struct oracle_mask *m = oracle_mask_create(W, H);

	CHECK(ot && m, "setup");
	for (int rule = RD_FILL_NONZERO; ot && m && rule <= RD_FILL_EVEN_ODD; rule++) {
		struct rd_conn *c = canvas(RD_AA_NONE);
		struct front f;

		if (!c)
			break;
		rd_set_fill_rule(c, (enum rd_fill_rule)rule);
		rd_polygon(c, tangled, tangled_counts, 3);
		CHECK(show(c, &f), "rule %d: shown", rule);
		CHECK(oracle_centres(m, ot, tangled_counts, 3,
				     rule == RD_FILL_NONZERO ? ORACLE_NONZERO : ORACLE_EVEN_ODD) == 0,
		      "oracle");
		CHECK(mask_mismatches(&f, m) == 0, "rule %d: %d pixels differ from the centre test",
		      rule, mask_mismatches(&f, m));
		front_free(&f);
		rd_disconnect(c);
	}
	oracle_mask_destroy(m);
	free(ot);
}

/* Aliased hairlines, some reaching far off the display: exactly the Bresenham pixels. */
static void aliased_lines_are_exact_bresenham(void)
{
	static const struct rd_point ends[][2] = {
		{{3.5f, 4.25f}, {150.75f, 30.5f}},    {{20.125f, 115.5f}, {35.5f, 2.75f}},
		{{140.5f, 100.5f}, {10.5f, 90.5f}},   {{-3000.25f, 70.5f}, {4000.75f, 75.125f}},
		{{80.3f, -9000.6f}, {95.7f, 9000.2f}}, {{60.5f, 60.5f}, {100.5f, 100.5f}},
		{{159.99f, 0.01f}, {0.01f, 119.99f}},
	};
	struct oracle_mask *m = oracle_mask_create(W, H);
	struct rd_conn *c = canvas(RD_AA_NONE);
	struct front f;

	CHECK(m && c, "setup");
	if (!m || !c)
		goto out;
	for (size_t i = 0; i < sizeof(ends) / sizeof(ends[0]); i++) {
		rd_line(c, ends[i][0].x, ends[i][0].y, ends[i][1].x, ends[i][1].y);
		CHECK(oracle_line(m, (struct oracle_pt){ends[i][0].x, ends[i][0].y},
				  (struct oracle_pt){ends[i][1].x, ends[i][1].y}) == 0,
		      "oracle line %zu", i);
	}
	CHECK(show(c, &f), "shown");
	CHECK(mask_mismatches(&f, m) == 0, "%d pixels differ from the exact Bresenham",
	      mask_mismatches(&f, m));
	front_free(&f);
out:
	oracle_mask_destroy(m);
	rd_disconnect(c);
}

/* p in the frame turned by angle a around origin o: u along, v across. */
static struct oracle_pt turned(struct oracle_pt o, double a, double u, double v)
{
	return (struct oracle_pt){o.x + u * cos(a) - v * sin(a), o.y + u * sin(a) + v * cos(a)};
}

/*
 * Wide strokes against their outlines built here: a line with butt and
 * with square caps is a rectangle; a right-angled polyline is an L whose
 * outer corner is the miter tip, or cut off by the bevel.
 */
static void wide_strokes_match_their_outlines(void)
{
	const struct oracle_pt o = {25.5, 15.25};
	const double a = 0.3, l1 = 70, l2 = 50, w = 9.5, h = w / 2;
	struct oracle_image *img = oracle_image_create(W, H);

	CHECK(img, "setup");
	for (int k = 0; img && k < 4; k++) {
		struct oracle_pt b = turned(o, a, l1, 0), e = turned(o, a, l1, l2), q[7];
		/* float on the wire: off the outline's doubles by 1e-5 px at most */
		struct rd_point pl[3] = {{(float)o.x, (float)o.y}, {(float)b.x, (float)b.y},
					 {(float)e.x, (float)e.y}};
		struct rd_conn *c = canvas(RD_AA_EXACT);
		double ext = k == 1 ? h : 0;
		uint32_t n;
		struct front f;

		if (!c)
			break;
		if (k < 2) { /* a line, butt then square caps */
			rd_set_stroke(c, (float)w, k ? RD_CAP_SQUARE : RD_CAP_BUTT, RD_JOIN_MITER, 4);
			rd_line(c, pl[0].x, pl[0].y, pl[1].x, pl[1].y);
			q[0] = turned(o, a, -ext, -h);
			q[1] = turned(o, a, l1 + ext, -h);
			q[2] = turned(o, a, l1 + ext, h);
			q[3] = turned(o, a, -ext, h);
			n = 4;
		} else if (k == 2) { /* square caps, miter join */
			rd_set_stroke(c, (float)w, RD_CAP_SQUARE, RD_JOIN_MITER, 4);
			rd_polyline(c, pl, 3, false);
			q[0] = turned(o, a, -h, -h);
			q[1] = turned(o, a, l1 + h, -h);
			q[2] = turned(o, a, l1 + h, l2 + h);
			q[3] = turned(o, a, l1 - h, l2 + h);
			q[4] = turned(o, a, l1 - h, h);
			q[5] = turned(o, a, -h, h);
			n = 6;
		} else { /* butt caps, bevel join */
			rd_set_stroke(c, (float)w, RD_CAP_BUTT, RD_JOIN_BEVEL, 4);
			rd_polyline(c, pl, 3, false);
			q[0] = turned(o, a, 0, -h);
			q[1] = turned(o, a, l1, -h);
			q[2] = turned(o, a, l1 + h, 0);
			q[3] = turned(o, a, l1 + h, l2);
			q[4] = turned(o, a, l1 - h, l2);
			q[5] = turned(o, a, l1 - h, h);
			q[6] = turned(o, a, 0, h);
			n = 7;
		}
		CHECK(show(c, &f), "stroke %d shown", k);
		CHECK(oracle_area(img, q, &n, 1) == 0, "oracle");
		CHECK(worst_vs_coverage(&f, img) <= 1.5, "stroke %d: %.2f/255 off its outline", k,
		      worst_vs_coverage(&f, img));
		CHECK(rd_sync(c, NULL) == 0, "stroke %d: a request was refused", k);
		front_free(&f);
		rd_disconnect(c);
	}
	oracle_image_destroy(img);
}

/* One client's layer: a translucent clear with a translucent rectangle drawn over it. */
struct layer {
	int x, y, w, h, z;
	bool visible;
	uint32_t fill, box; /* 0xAARRGGBB, not premultiplied */
	int bx, by, bw, bh; /* the box in layer pixels */
	struct rd_conn *c;
};

/* Premultiplied SRC_OVER of argb over the premultiplied p[4] (a, r, g, b in 0 .. 1). */
static void over(double p[4], uint32_t argb)
{
	double a = (argb >> 24) / 255.0;

	for (int ch = 0; ch < 4; ch++) {
		double v = ch ? (argb >> (24 - 8 * ch) & 0xff) / 255.0 * a : a;

		p[ch] = v + p[ch] * (1 - a);
	}
}

/* What the layer holds at display pixel (x, y), premultiplied; false outside it. */
static bool layer_pixel(const struct layer *l, int x, int y, double p[4])
{
	int lx = x - l->x, ly = y - l->y;

	if (!l->visible || lx < 0 || ly < 0 || lx >= l->w || ly >= l->h)
		return false;
	memset(p, 0, 4 * sizeof(*p));
	over(p, l->fill);
	if (lx >= l->bx && ly >= l->by && lx < l->bx + l->bw && ly < l->by + l->bh) {
		double q[4] = {0};

		over(q, l->box);
		for (int ch = 0; ch < 4; ch++)
			p[ch] = q[ch] + p[ch] * (1 - q[0]);
	}
	return true;
}

/* The display pixel: the layers in ascending z over black. */
static uint32_t composed(const struct layer *ls, int n, int x, int y)
{
	double out[4] = {1, 0, 0, 0};
	uint32_t xrgb = 0;

	for (int z = -100; z <= 100; z++) {
		for (int i = 0; i < n; i++) {
			double p[4];

			if (ls[i].z != z || !layer_pixel(&ls[i], x, y, p))
				continue;
			for (int ch = 0; ch < 4; ch++)
				out[ch] = p[ch] + out[ch] * (1 - p[0]);
		}
	}
	for (int ch = 1; ch < 4; ch++)
		xrgb |= (uint32_t)lround(out[ch] * 255) << (24 - 8 * ch);
	return xrgb;
}

static void check_composed(struct layer *ls, int n, const char *what)
{
	struct front f;
	int bad = 0, worst = 0;

	for (int i = 0; i < n; i++) {
		int64_t frame;

		rd_layer(ls[i].c, ls[i].x, ls[i].y, (uint32_t)ls[i].w, (uint32_t)ls[i].h, ls[i].z,
			 ls[i].visible);
		frame = rd_present(ls[i].c);
		CHECK(frame > 0 && rd_wait_presented(ls[i].c, (uint32_t)frame,
						     HARNESS_TIMEOUT_MS) == 0,
		      "%s: layer %d not presented", what, i);
	}
	CHECK(front_read(&d, &f) == 0, "%s: front page", what);
	for (int y = 0; f.xrgb && y < H; y++) {
		for (int x = 0; x < W; x++) {
			uint32_t want = composed(ls, n, x, y);
			int e = pixel_diff(f.xrgb[y * W + x], want);

			worst = e > worst ? e : worst;
			if (e > 2 && bad++ == 0)
				CHECK(0, "%s: pixel (%d, %d) is 0x%06x, expected 0x%06x", what, x, y,
				      f.xrgb[y * W + x], want);
		}
	}
	CHECK(bad == 0, "%s: %d pixels off by more than 2/255 (worst %d)", what, bad, worst);
	front_free(&f);
}

static void three_clients_compose_src_over_in_z_order(void)
{
	struct layer ls[3] = {
		{0, 0, W, H, 0, true, 0xff204060, 0x8000ff00, 20, 20, 60, 40, NULL},
		{30, 10, 90, 70, 5, true, 0x60ff0000, 0xa00000ff, 10, 10, 40, 30, NULL},
		{70, 50, 80, 60, 3, true, 0xc0ffff00, 0x40ffffff, 5, 30, 50, 20, NULL},
	};

	for (int i = 0; i < 3; i++) {
		CHECK(rd_connect(d.socket, &ls[i].c) == 0, "connect %d", i);
		if (!ls[i].c)
			goto out;
		/* sized first: a new size starts transparent */
		rd_layer(ls[i].c, ls[i].x, ls[i].y, (uint32_t)ls[i].w, (uint32_t)ls[i].h, ls[i].z,
			 true);
		rd_clear(ls[i].c, ls[i].fill);
		rd_set_color(ls[i].c, ls[i].box);
		rd_rect(ls[i].c, (float)ls[i].bx, (float)ls[i].by, (float)ls[i].bw,
			(float)ls[i].bh);
	}
	check_composed(ls, 3, "z 0, 5, 3");
	ls[2].z = 9;
	check_composed(ls, 3, "restacked to z 0, 5, 9");
	ls[1].visible = false;
	check_composed(ls, 3, "middle layer hidden");
	ls[1].visible = true;
	ls[1].x = -40;
	ls[1].y = 75;
	check_composed(ls, 3, "layer moved partly off the display");
	for (int i = 0; i < 3; i++)
		CHECK(rd_sync(ls[i].c, NULL) == 0, "client %d: a request was refused", i);
out:
	for (int i = 0; i < 3; i++)
		rd_disconnect(ls[i].c);
}

/* SIGSTOP the daemon and wait until it is stopped: true when it is. */
static bool stop_daemon(void)
{
	char path[64], stat[256];

	snprintf(path, sizeof(path), "/proc/%d/stat", (int)d.pid);
	if (kill(d.pid, SIGSTOP) < 0)
		return false;
	for (int i = 0; i < HARNESS_TIMEOUT_MS; i++) {
		FILE *f = fopen(path, "r");
		size_t n = f ? fread(stat, 1, sizeof(stat) - 1, f) : 0;
		char *end;

		if (f)
			fclose(f);
		stat[n] = '\0';
		end = strrchr(stat, ')');
		if (end && end[1] == ' ' && end[2] == 'T')
			return true;
		usleep(1000);
	}
	return false;
}

static long elapsed_ms(const struct timespec *t0)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (t.tv_sec - t0->tv_sec) * 1000 + (t.tv_nsec - t0->tv_nsec) / 1000000;
}

/*
 * A frame the display cannot show (the daemon is stopped) times out after
 * the time asked for, and arrives once the daemon runs again; a frame never
 * presented is refused at once.
 */
static void wait_presented_times_out_for_a_frame_not_shown(void)
{
	struct rd_conn *c = canvas(RD_AA_EXACT);
	struct timespec t0;
	int64_t frame;
	int ret;

	if (!c)
		return;
	CHECK(rd_wait_presented(c, 1, 100) == -EINVAL, "frame 1 waited for before its present");
	CHECK(stop_daemon(), "stop the daemon");
	frame = rd_present(c);
	CHECK(frame == 1, "frame %lld", (long long)frame);
	clock_gettime(CLOCK_MONOTONIC, &t0);
	ret = rd_wait_presented(c, 1, 300);
	CHECK(ret == -ETIMEDOUT, "wait returned %d for a frame the display cannot show", ret);
	CHECK(elapsed_ms(&t0) >= 290, "timed out after %ld ms of 300", elapsed_ms(&t0));
	CHECK(rd_presented(c, NULL) == 0, "frame reported shown");
	CHECK(rd_wait_presented(c, 2, 100) == -EINVAL, "frame 2 waited for before its present");
	CHECK(kill(d.pid, SIGCONT) == 0, "continue the daemon");
	CHECK(rd_wait_presented(c, 1, HARNESS_TIMEOUT_MS) == 0, "frame 1 not shown after all");
	rd_disconnect(c);
}

/*
 * An application's own loop: several frames presented while the daemon is
 * stopped (so that rd_present(), which takes the events already waiting,
 * finds none), then poll() on rd_fd() and rd_dispatch(). Every frame gets
 * its PRESENTED, in order: the newest frame shown and its time never go
 * back, ending at the last.
 */
static void poll_loop_receives_presented_in_order(void)
{
	enum { FRAMES = 6 };
	struct rd_conn *c = canvas(RD_AA_EXACT);
	uint32_t last = 0;
	uint64_t last_ns = 0;
	int events = 0;

	if (!c || rd_sync(c, NULL) < 0)
		goto out;
	CHECK(stop_daemon(), "stop the daemon");
	for (int i = 0; i < FRAMES; i++) {
		rd_rect(c, (float)(10 * i), 10, 8, 8);
		CHECK(rd_present(c) == i + 1, "frame %d", i + 1);
	}
	CHECK(rd_presented(c, NULL) == 0, "a frame shown while the daemon is stopped");
	CHECK(kill(d.pid, SIGCONT) == 0, "continue the daemon");
	while (last < FRAMES) {
		struct pollfd p = {rd_fd(c), POLLIN, 0};
		uint64_t ns;
		uint32_t shown;
		int n;

		if (poll(&p, 1, HARNESS_TIMEOUT_MS) != 1)
			break;
		n = rd_dispatch(c);
		CHECK(n >= 0, "dispatch: %d", n);
		if (n < 0)
			break;
		events += n;
		shown = rd_presented(c, &ns);
		CHECK(shown >= last && ns >= last_ns, "frame %u at %llu ns after frame %u at %llu ns",
		      shown, (unsigned long long)ns, last, (unsigned long long)last_ns);
		last = shown;
		last_ns = ns;
	}
	CHECK(last == FRAMES, "frames shown: %u of %d", last, FRAMES);
	CHECK(events == FRAMES, "%d events for %d frames", events, FRAMES);
out:
	rd_disconnect(c);
}

static bool same_pixels(const struct front *a, const struct front *b)
{
	return a->xrgb && b->xrgb && !memcmp(a->xrgb, b->xrgb, (size_t)W * H * 4);
}

/*
 * Drawing the daemon has carried out (after a round trip) stays off the
 * screen until its client presents, even while another client's frames are
 * composed over it.
 */
static void front_page_unchanged_until_present(void)
{
	struct rd_conn *a = canvas(RD_AA_EXACT), *b = NULL;
	struct front f0 = {0}, f1 = {0}, f2 = {0}, f3 = {0};
	static const struct rd_point tri[3] = {{5, 5}, {150, 20}, {40, 110}};
	static const uint32_t three = 3;

	CHECK(rd_connect(d.socket, &b) == 0, "connect");
	if (!a || !b)
		goto out;
	rd_clear(a, 0xff0000c0);
	CHECK(show(a, &f0), "first frame");
	rd_set_color(a, 0xffff0000);
	rd_rect(a, 0, 0, W, H);
	rd_polygon(a, tri, &three, 1);
	rd_clear(a, 0xff00ff00);
	CHECK(rd_sync(a, NULL) == 0, "drawing refused");
	CHECK(front_read(&d, &f1) == 0 && same_pixels(&f0, &f1) && f1.frame == f0.frame,
	      "front page changed without a present");
	rd_layer(b, 100, 80, 30, 20, 1, true);
	rd_clear(b, 0xffffffff);
	CHECK(show(b, &f2), "the other client's frame");
	for (int y = 0; f2.xrgb && y < H; y++) {
		for (int x = 0; x < W; x++) {
			bool in_b = x >= 100 && x < 130 && y >= 80 && y < 100;
			uint32_t want = in_b ? 0xffffff : 0x0000c0;

			if (f2.xrgb[y * W + x] != want) {
				CHECK(0, "pixel (%d, %d) is 0x%06x, expected 0x%06x beside the other frame",
				      x, y, f2.xrgb[y * W + x], want);
				y = H;
				break;
			}
		}
	}
	CHECK(show(a, &f3), "the drawing presented");
	CHECK(f3.xrgb && f3.xrgb[0] == 0x00ff00 && f3.xrgb[110 * W + 150] == 0x00ff00 &&
		      f3.xrgb[90 * W + 110] == 0xffffff,
	      "the presented frame is not shown");
out:
	front_free(&f0);
	front_free(&f1);
	front_free(&f2);
	front_free(&f3);
	rd_disconnect(a);
	rd_disconnect(b);
}

int main(void)
{
	make_tangled();
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(aa_polygons_match_the_oracle);
	RUN(far_coordinates_are_drawn_as_given);
	RUN(aliased_polygons_set_pixel_centres);
	RUN(aliased_lines_are_exact_bresenham);
	RUN(wide_strokes_match_their_outlines);
	RUN(three_clients_compose_src_over_in_z_order);
	RUN(wait_presented_times_out_for_a_frame_not_shown);
	RUN(poll_loop_receives_presented_in_order);
	RUN(front_page_unchanged_until_present);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
