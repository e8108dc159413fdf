// SPDX-License-Identifier: MIT
/*
 * gudbench: what a GUD display is sent for a panel's frames, rasterd's
 * flush plan (GUD_FLUSH_RECTS: several rectangles where the damage lies far
 * apart) against the Linux host driver's (GUD_FLUSH_BOUNDING: one bounding
 * rectangle), both built by gud_flush.c on the same frames and damage.
 *
 * The frames: a 480x320 instrument panel drawn with the rasterizer, a
 * gauge whose needle moves, a six-digit counter and a scrolling graph, far
 * apart. Three sequences of FRAMES frames, each frame's damage what changed:
 *   1%    the needle and the counter's changing digits
 *   10%   those and the graph, which scrolls
 *   full  the whole panel sliding sideways over a gradient whose colours
 *         turn: every pixel changes
 * in XRGB8888 and RGB565, with LZ4 and without.
 *
 * Bytes over USB: each band's bulk bytes plus its SET_BUFFER control
 * transfer (8 setup + 25 data bytes). Frames per second from a transport
 * model of USB 2.0 high speed: bulk data at BULK_BYTES_PER_S, plus
 * TRANSFER_S for each transfer (a band is two: SET_BUFFER, then its bulk
 * OUT; the host waits for each to complete, at least the next microframe),
 * plus the plan's CPU time measured here (converting, compressing), the
 * device's decompression not counted. Figures are medians over frames;
 * CPU times medians over BENCH_REPS runs of each frame. breakeven_transfer_us
 * is the time a transfer would have to cost for both plans to be as fast:
 * rasterd's sends more bands, the bounding rectangle more bytes.
 *
 * One "bench gud" line per sequence, format and compression, with
 * target=rasterd_bytes<=kernel_bytes (over the whole sequence) pass=yes|no.
 * usage: gudbench
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backends/gud_flush.h"
#include "raster.h"
#include "timing.h"

#define W 480
#define H 320
#define FRAMES 120
#define BENCH_REPS 5
#define BULK_BYTES_PER_S 40e6
#define TRANSFER_S 125e-6
#define CONTROL_BYTES (8 + sizeof(struct gud_set_buffer))

#define BG 0xff101820u
#define PI 3.14159265358979323846

enum seq { SEQ_1, SEQ_10, SEQ_FULL, SEQ_COUNT };
static const char *const seq_names[SEQ_COUNT] = {"1%", "10%", "full"};

struct panel {
	struct raster_ctx *ctx;
	struct raster_surface s;
	struct raster_style st;
};

/* Where each part of the panel is, before the full sequence's slide. */
#define GAUGE_X 110.0
#define GAUGE_Y 150.0
#define NEEDLE_R 52.0
#define DIGITS_X 330
#define DIGITS_Y 16
#define DIGIT_W 16
#define DIGIT_H 26
#define GRAPH                                                                                      \
	(struct raster_rect)                                                                       \
	{                                                                                          \
		228, 240, 470, 296                                                                 \
	}

/* The state shown at frame t of a sequence. */
struct state {
	double needle_deg;
	unsigned counter;
	int graph_scroll;
	int slide;
	int wallpaper; /* < 0: the flat background, else the gradient's phase */
};

static struct state state_at(enum seq q, int t)
{
	/* The needle sweeps 2 degrees a frame, back and forth over 240. */
	int sweep = (2 * t) % 480;

	return (struct state){
		.needle_deg = -120 + (sweep < 240 ? sweep : 480 - sweep),
		.counter = 4711u + (unsigned)t,
		.graph_scroll = q == SEQ_1 ? 0 : 3 * t,
		.slide = q == SEQ_FULL ? (7 * t) % W : 0,
		.wallpaper = q == SEQ_FULL ? t : -1,
	};
}

static void fill(struct panel *p, const struct raster_point *pts, uint32_t n, uint32_t color)
{
	p->st.color = color;
	raster_fill_polygon(p->ctx, &p->s, pts, &n, 1, &p->st);
}

static void stroke(struct panel *p, const struct raster_point *pts, uint32_t n, double width,
		   bool closed, uint32_t color)
{
	p->st.color = color;
	p->st.line_width = width;
	raster_stroke_polyline(p->ctx, &p->s, pts, n, closed, &p->st);
}

static void rect(struct panel *p, double x, double y, double w, double h, uint32_t color)
{
	p->st.color = color;
	raster_fill_rect(p->ctx, &p->s, x, y, w, h, &p->st);
}

static void needle_points(double deg, double ox, struct raster_point out[3])
{
	double a = (deg - 90) * PI / 180, c = cos(a), s = sin(a);

	out[0] = (struct raster_point){GAUGE_X + ox + NEEDLE_R * c, GAUGE_Y + NEEDLE_R * s};
	out[1] = (struct raster_point){GAUGE_X + ox - 4 * s, GAUGE_Y + 4 * c};
	out[2] = (struct raster_point){GAUGE_X + ox + 4 * s, GAUGE_Y - 4 * c};
}

static void draw_gauge(struct panel *p, double ox, double deg)
{
	struct raster_point ring[72], needle[3], hub[16];

	for (int i = 0; i < 72; i++)
		ring[i] = (struct raster_point){GAUGE_X + ox + 80 * cos(i * PI / 36),
						GAUGE_Y + 80 * sin(i * PI / 36)};
	stroke(p, ring, 72, 3, true, 0xff5080a0);
	for (int i = 0; i <= 12; i++) {
		double a = (-120 + 20 * i - 90) * PI / 180;
		struct raster_point tick[2] = {
			{GAUGE_X + ox + 64 * cos(a), GAUGE_Y + 64 * sin(a)},
			{GAUGE_X + ox + 74 * cos(a), GAUGE_Y + 74 * sin(a)},
		};

		stroke(p, tick, 2, i % 3 ? 1.5 : 3, false, 0xffc0d0e0);
	}
	needle_points(deg, ox, needle);
	fill(p, needle, 3, 0xffff6020);
	for (int i = 0; i < 16; i++)
		hub[i] = (struct raster_point){GAUGE_X + ox + 7 * cos(i * PI / 8),
					       GAUGE_Y + 7 * sin(i * PI / 8)};
	fill(p, hub, 16, 0xffe0e0e0);
}

/* Seven segments, like text on such panels: bit i lights segment i (a..g). */
static const uint8_t segments[10] = {0x3f, 0x06, 0x5b, 0x4f, 0x66, 0x6d, 0x7d, 0x07, 0x7f, 0x6f};

static struct raster_rect digit_cell(int i, int ox)
{
	int x = DIGITS_X + ox + i * (DIGIT_W + 4);

	return (struct raster_rect){x, DIGITS_Y, x + DIGIT_W, DIGITS_Y + DIGIT_H};
}

static void draw_digit(struct panel *p, struct raster_rect c, unsigned d)
{
	static const double seg[7][4] = {
		{2, 0, 12, 3},	{13, 2, 3, 10}, {13, 14, 3, 10},  {2, 23, 12, 3},
		{0, 14, 3, 10}, {0, 2, 3, 10},	{2, 11.5, 12, 3},
	};

	for (int i = 0; i < 7; i++)
		rect(p, c.x0 + seg[i][0], c.y0 + seg[i][1], seg[i][2], seg[i][3],
		     segments[d] & (1u << i) ? 0xff40ff80 : 0xff183020);
}

static unsigned digit_of(unsigned counter, int i)
{
	for (int k = 5; k > i; k--)
		counter /= 10;
	return counter % 10;
}

static void draw_graph(struct panel *p, int ox, int scroll)
{
	struct raster_rect g = GRAPH, clip = p->s.clip;
	struct raster_point line[122];
	int n = 0;

	/* The trace's ends stay inside its box, as a client would clip them. */
	p->s.clip =
		raster_rect_intersect(clip, (struct raster_rect){g.x0 + ox, g.y0, g.x1 + ox, g.y1});

	rect(p, g.x0 + ox, g.y0, g.x1 - g.x0, g.y1 - g.y0, 0xff18242e);
	for (int x = 20 - scroll % 20; x < g.x1 - g.x0; x += 20)
		rect(p, g.x0 + ox + x, g.y0, 1, g.y1 - g.y0, 0xff283848);
	for (int x = 0; x <= g.x1 - g.x0; x += 2) {
		double u = x + scroll;

		line[n++] = (struct raster_point){g.x0 + ox + x, (g.y0 + g.y1) / 2.0 +
									 16 * sin(0.045 * u) +
									 6 * sin(0.23 * u)};
	}
	stroke(p, line, (uint32_t)n, 2, false, 0xfff0c040);
	p->s.clip = clip;
}

/* A gradient over the whole panel, its corners' colours turning with phase. */
static void draw_wallpaper(struct panel *p, int phase)
{
	struct raster_vertex v[4] = {{0}};
	const double xy[4][2] = {{0, 0}, {W, 0}, {0, H}, {W, H}};

	for (int i = 0; i < 4; i++) {
		unsigned k = (unsigned)(phase + 40 * i) % 160;
		unsigned c = k < 80 ? k : 160 - k;

		v[i] = (struct raster_vertex){.x = xy[i][0],
					      .y = xy[i][1],
					      .w = 1,
					      .color = 0xff000000u | (16 + c) << 16 |
						       (24 + c / 2) << 8 | (48 + (80 - c) / 2)};
	}
	struct raster_mesh m = {.vertices = v,
				.nvertices = 4,
				.attrs = RASTER_VERTEX_COLOR,
				.nindices = 4,
				.topology = RASTER_TRIANGLE_STRIP};

	raster_draw_mesh(p->ctx, &p->s, &m, &p->st, NULL, NULL);
}

/* Everything of state s inside clip. */
static void draw(struct panel *p, const struct state *s, struct raster_rect clip)
{
	p->s.clip = clip;
	raster_clear(&p->s, &clip, BG);
	if (s->wallpaper >= 0)
		draw_wallpaper(p, s->wallpaper);
	for (int copy = -1; copy <= 0; copy++) {
		int ox = s->slide + copy * W;

		draw_gauge(p, ox, s->needle_deg);
		for (int i = 0; i < 6; i++)
			draw_digit(p, digit_cell(i, ox), digit_of(s->counter, i));
		draw_graph(p, ox, s->graph_scroll);
		rect(p, 16 + ox, 290, 150, 10, 0xff304050);
	}
}

static struct raster_rect bounds(const struct raster_point *pts, int n, int grow)
{
	double x0 = pts[0].x, y0 = pts[0].y, x1 = x0, y1 = y0;

	for (int i = 1; i < n; i++) {
		x0 = fmin(x0, pts[i].x);
		y0 = fmin(y0, pts[i].y);
		x1 = fmax(x1, pts[i].x);
		y1 = fmax(y1, pts[i].y);
	}
	return (struct raster_rect){(int32_t)floor(x0) - grow, (int32_t)floor(y0) - grow,
				    (int32_t)ceil(x1) + grow, (int32_t)ceil(y1) + grow};
}

/* What changed from a to b: what a client of rasterd would declare. */
static void damage_of(enum seq q, const struct state *a, const struct state *b, struct damage *d)
{
	struct raster_point na[3], nb[3];

	damage_clear(d);
	if (q == SEQ_FULL) {
		damage_add(d, raster_rect_of_size(W, H));
		return;
	}
	needle_points(a->needle_deg, 0, na);
	needle_points(b->needle_deg, 0, nb);
	damage_add(d, raster_rect_union(bounds(na, 3, 2), bounds(nb, 3, 2)));
	for (int i = 0; i < 6; i++)
		if (digit_of(a->counter, i) != digit_of(b->counter, i))
			damage_add(d, digit_cell(i, 0));
	if (a->graph_scroll != b->graph_scroll)
		damage_add(d, GRAPH);
}

static uint64_t damage_area(const struct damage *d)
{
	uint64_t a = 0;

	for (size_t i = 0; i < d->n; i++)
		a += (uint64_t)(d->r[i].x1 - d->r[i].x0) * (uint64_t)(d->r[i].y1 - d->r[i].y0);
	return a;
}

/* One plan's figures for one frame. */
struct frame_cost {
	double bytes, rects, seconds, cpu_ms;
};

static int cost(struct gud_flush_plan *plan, const struct gud_flush_params *params,
		const uint32_t *frame, const struct damage *d, struct frame_cost *out)
{
	double ms[BENCH_REPS];
	int ret = 0;

	for (int r = 0; r < BENCH_REPS && !ret; r++) {
		double t0 = timing_now_ms();

		ret = gud_flush_plan_build(plan, params, frame, W, d);
		ms[r] = timing_now_ms() - t0;
	}
	if (ret)
		return ret;
	out->cpu_ms = timing_median(ms, BENCH_REPS);
	out->bytes = (double)plan->bulk_bytes + (double)(plan->nbands * CONTROL_BYTES);
	out->rects = (double)plan->nbands;
	out->seconds = out->bytes / BULK_BYTES_PER_S + 2.0 * (double)plan->nbands * TRANSFER_S +
		       out->cpu_ms / 1000;
	return 0;
}

static double median_of(struct frame_cost *c, size_t n, size_t field)
{
	double v[FRAMES];

	for (size_t i = 0; i < n; i++)
		v[i] = ((double *)&c[i])[field];
	return timing_median(v, n);
}

#define FIELD(name) (offsetof(struct frame_cost, name) / sizeof(double))

struct result {
	struct frame_cost f[2][FRAMES]; /* [plan][frame] */
	double total_bytes[2], total_s[2], damage;
	int worse;
};

/* The frame drawn damage after damage equals the last state drawn whole: the damage was all. */
static int damage_was_whole(struct panel *p, const struct state *last)
{
	size_t bytes = (size_t)W * H * 4;
	uint32_t *kept = malloc(bytes);
	int ret = kept ? 0 : -ENOMEM;

	if (kept) {
		memcpy(kept, p->s.pixels, bytes);
		draw(p, last, raster_rect_of_size(W, H));
		ret = memcmp(kept, p->s.pixels, bytes) ? -EFAULT : 0;
		free(kept);
	}
	return ret;
}

static int run_seq(struct panel *p, enum seq q, uint8_t format, bool lz4, struct result *r)
{
	struct gud_flush_plan plan = {0};
	struct gud_flush_params params[2] = {
		{format, W, H, 0, lz4, GUD_FLUSH_RECTS},
		{format, W, H, 0, lz4, GUD_FLUSH_BOUNDING},
	};
	struct state prev = state_at(q, 0);
	struct damage d;
	uint64_t area = 0;
	int ret = 0;

	memset(r, 0, sizeof(*r));
	draw(p, &prev, raster_rect_of_size(W, H));
	for (int t = 1; t <= FRAMES && !ret; t++) {
		struct state now = state_at(q, t);

		damage_of(q, &prev, &now, &d);
		for (size_t i = 0; i < d.n; i++)
			draw(p, &now, d.r[i]);
		area += damage_area(&d);
		for (int k = 0; k < 2 && !ret; k++) {
			struct frame_cost *c = &r->f[k][t - 1];

			ret = cost(&plan, &params[k], p->s.pixels, &d, c);
			r->total_bytes[k] += c->bytes;
			r->total_s[k] += c->seconds;
		}
		r->worse += r->f[0][t - 1].bytes > r->f[1][t - 1].bytes;
		prev = now;
	}
	r->damage = 100.0 * (double)area / ((double)FRAMES * W * H);
	gud_flush_plan_finish(&plan);
	return ret ? ret : damage_was_whole(p, &prev);
}

/*
 * The time a transfer would have to cost for both plans to take as long
 * over the sequence: rasterd's is the faster below it. NaN when both send
 * as many bands.
 */
static double breakeven_us(const struct result *r)
{
	double bytes[2] = {0, 0}, bands[2] = {0, 0}, cpu_s[2] = {0, 0};

	for (int k = 0; k < 2; k++)
		for (int t = 0; t < FRAMES; t++) {
			bytes[k] += r->f[k][t].bytes;
			bands[k] += r->f[k][t].rects;
			cpu_s[k] += r->f[k][t].cpu_ms / 1000;
		}
	if (bands[0] == bands[1])
		return NAN;
	return 1e6 * ((bytes[1] - bytes[0]) / BULK_BYTES_PER_S + cpu_s[1] - cpu_s[0]) /
	       (2 * (bands[0] - bands[1]));
}

static void report(enum seq q, uint8_t format, bool lz4, struct result *r)
{
	static const char *const plan[2] = {"rasterd", "kernel"};

	printf("bench gud seq=%s format=%s lz4=%s damage_pct=%.2f", seq_names[q],
	       gud_format_name(format), lz4 ? "yes" : "no", r->damage);
	for (int k = 0; k < 2; k++)
		printf(" %s_bytes=%.0f %s_bands=%.1f %s_cpu_ms=%.3f %s_fps=%.0f", plan[k],
		       median_of(r->f[k], FRAMES, FIELD(bytes)), plan[k],
		       median_of(r->f[k], FRAMES, FIELD(rects)), plan[k],
		       median_of(r->f[k], FRAMES, FIELD(cpu_ms)), plan[k], FRAMES / r->total_s[k]);
	printf(" bytes_ratio=%.3f fps_ratio=%.2f breakeven_transfer_us=%.0f worse_frames=%d "
	       "target=rasterd_bytes<=kernel_bytes pass=%s\n",
	       r->total_bytes[0] / r->total_bytes[1], r->total_s[1] / r->total_s[0],
	       breakeven_us(r), r->worse, r->total_bytes[0] <= r->total_bytes[1] ? "yes" : "no");
	fflush(stdout);
}

int main(void)
{
	static const uint8_t formats[] = {GUD_FORMAT_RGB565, GUD_FORMAT_XRGB8888};
	static struct result r;
	struct panel p = {.ctx = raster_ctx_create(), .st = raster_style_default()};
	int ret = 0;

	p.s = (struct raster_surface){.pixels = calloc((size_t)W * H, 4),
				      .width = W,
				      .height = H,
				      .stride = W,
				      .clip = raster_rect_of_size(W, H)};
	if (!p.ctx || !p.s.pixels) {
		fprintf(stderr, "gudbench: out of memory\n");
		return 1;
	}
	printf("bench gud model: %dx%d, %d frames a sequence, bulk %.0f MB/s, %.0f us a "
	       "transfer, 2 transfers a band, %zu control bytes a band\n",
	       W, H, FRAMES, BULK_BYTES_PER_S / 1e6, TRANSFER_S * 1e6, CONTROL_BYTES);
	for (int q = 0; q < SEQ_COUNT && !ret; q++)
		for (size_t f = 0; f < sizeof(formats) && !ret; f++)
			for (int lz4 = 0; lz4 < 2 && !ret; lz4++) {
				ret = run_seq(&p, (enum seq)q, formats[f], lz4, &r);
				if (!ret)
					report((enum seq)q, formats[f], lz4, &r);
			}
	if (ret)
		fprintf(stderr, "gudbench: %s\n", strerror(-ret));
	free(p.s.pixels);
	raster_ctx_destroy(p.ctx);
	return ret ? 1 : 0;
}
