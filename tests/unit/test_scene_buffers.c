// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser for the stencil, mask, colour-write, accum,
 * motion, flood and freebuffers commands (client/rasterctl/SCENE.md): each
 * parsed to the values the format defines, its defaults where words are
 * left out, every limit's first value past it refused, and each unknown
 * name answered with every name that is known.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "scene_line.h"

static const char *const funcs[] = {"never",   "less",	 "lequal",   "equal",
				    "greater", "gequal", "notequal", "always"};
static const char *const ops[] = {"keep", "zero",      "replace",   "incr",
				  "decr", "incr-wrap", "decr-wrap", "invert"};

static void test_stencil(void)
{
	char line[96];
	int good = 0;

	CHECK(parse("stencil off") == 1 && cmd.op == SCENE_STENCIL && !cmd.u.stencil.enable, "off");
	CHECK(parse("stencil equal 1") == 1 && cmd.u.stencil.enable &&
		      cmd.u.stencil.func == RD_STENCIL_EQUAL && cmd.u.stencil.ref == 1 &&
		      cmd.u.stencil.mask == 0xff && cmd.u.stencil.write_mask == 0xff &&
		      cmd.u.stencil.op_fail == RD_STENCIL_KEEP &&
		      cmd.u.stencil.op_pass == RD_STENCIL_KEEP,
	      "defaults: mask and wmask 0xff, keep, keep");
	for (int f = 0; f < 8; f++) {
		for (int o = 0; o < 8; o++) {
			snprintf(line, sizeof(line), "stencil %s %d 0x%x pass=%s fail=%s wmask=%d",
				 funcs[f], f * 32 + o, 0x80 | o, ops[o], ops[7 - o], 255 - o);
			good += parse(line) == 1 && cmd.u.stencil.func == (enum rd_stencil_func)f &&
				cmd.u.stencil.ref == f * 32 + o &&
				cmd.u.stencil.mask == (0x80 | o) &&
				cmd.u.stencil.op_pass == (enum rd_stencil_op)o &&
				cmd.u.stencil.op_fail == (enum rd_stencil_op)(7 - o) &&
				cmd.u.stencil.write_mask == 255 - o;
		}
	}
	CHECK(good == 64, "%d of 64 functions and ops", good);
	CHECK(parse("stencil always 255 wmask=0") == 1 && cmd.u.stencil.ref == 255 &&
		      cmd.u.stencil.mask == 0xff && cmd.u.stencil.write_mask == 0,
	      "an option straight after REF");
	CHECK(refused_because("stencil always 256", "0 .. 255"), "ref 256: %s", why);
	CHECK(refused_because("stencil always -1", "0 .. 255"), "ref -1: %s", why);
	CHECK(refused_because("stencil always 1 0x100", "0 .. 255"), "mask 256: %s", why);
	CHECK(refused_because("stencil always 1 wmask=256", "0 .. 255"), "wmask 256: %s", why);
	CHECK(refused_because("stencil always", "0 .. 255"), "no ref: %s", why);
	CHECK(refused_because("stencil", "off never less lequal equal greater gequal notequal "
				 "always"),
	      "nothing: %s", why);
	CHECK(refused_because("stencil sometimes 1", "off never less lequal equal greater gequal "
					     "notequal always"),
	      "unknown function: %s", why);
	CHECK(refused_because("stencil always 1 pass=keeps",
		      "keep zero replace incr decr incr-wrap decr-wrap invert"),
	      "unknown op: %s", why);
	CHECK(refused_because("stencil always 1 pass=", "keep zero"), "empty op: %s", why);
	CHECK(refused_because("stencil always 1 0xff 7", "fail=OP, pass=OP or wmask=N"), "extra: %s", why);
	CHECK(refused_because("stencil always 1 zap=keep", "fail=OP, pass=OP or wmask=N"), "key: %s", why);
	CHECK(refused_because("stencil off 1", "arguments"), "off with more: %s", why);
	CHECK(parse("clearstencil 0x7f") == 1 && cmd.op == SCENE_CLEAR_STENCIL &&
		      cmd.u.clear == 0x7f,
	      "clearstencil");
	CHECK(refused_because("clearstencil 256", "0 .. 255") && refused_because("clearstencil", "arguments"),
	      "clearstencil 256, none: %s", why);
}

static void test_mask_and_color_write(void)
{
	static const char *const mops[] = {"replace", "intersect", "union", "subtract"};
	char line[64];
	int good = 0;

	CHECK(parse("mask off") == 1 && cmd.op == SCENE_MASK && !cmd.u.mask.use &&
		      !cmd.u.mask.write,
	      "off");
	CHECK(parse("mask use") == 1 && cmd.u.mask.use && !cmd.u.mask.write, "use");
	for (int o = 0; o < 4; o++) {
		snprintf(line, sizeof(line), "mask write %s", mops[o]);
		good += parse(line) == 1 && !cmd.u.mask.use && cmd.u.mask.write &&
			cmd.u.mask.op == (enum rd_mask_op)o;
		snprintf(line, sizeof(line), "mask use write %s", mops[o]);
		good += parse(line) == 1 && cmd.u.mask.use && cmd.u.mask.write &&
			cmd.u.mask.op == (enum rd_mask_op)o;
	}
	CHECK(good == 8, "%d of 8 mask states", good);
	CHECK(refused_because("mask write", "replace intersect union subtract"), "no op: %s", why);
	CHECK(refused_because("mask write xor", "replace intersect union subtract"), "xor: %s", why);
	CHECK(refused_because("mask", "off, use, write OP"), "nothing: %s", why);
	CHECK(refused_because("mask on", "off, use, write OP"), "on: %s", why);
	CHECK(refused_because("mask write union use", "after the mask op"), "trailing: %s", why);
	CHECK(parse("clearmask 0") == 1 && cmd.op == SCENE_CLEAR_MASK && cmd.u.clear == 0,
	      "clearmask");
	CHECK(refused_because("clearmask 1000", "0 .. 255"), "clearmask 1000: %s", why);
	CHECK(parse("colorwrite off") == 1 && cmd.op == SCENE_COLOR_WRITE && !cmd.u.color_write &&
		      parse("colorwrite on") == 1 && cmd.u.color_write,
	      "colorwrite");
	CHECK(refused_because("colorwrite yes", "(valid: on off)"), "yes: %s", why);
}

static void test_accum(void)
{
	static const char *const aops[] = {"load", "accum", "mult", "add", "return"};
	char line[64];
	int good = 0;

	for (int o = 0; o < 5; o++) {
		snprintf(line, sizeof(line), "accum %s %g", aops[o], -0.0625 * o);
		good += parse(line) == 1 && cmd.op == SCENE_ACCUM &&
			cmd.u.accum.op == (enum rd_accum_op)o &&
			cmd.u.accum.value == (float)(-0.0625 * o);
	}
	CHECK(good == 5, "%d of 5 ops", good);
	CHECK(refused_because("accum sum 1", "load accum mult add return"), "unknown: %s", why);
	CHECK(refused_because("accum accum nan", "finite") && refused_because("accum accum 1e39", "finite"),
	      "NaN, past float: %s", why);
	CHECK(refused_because("accum return", "arguments"), "no value: %s", why);
	CHECK(scene_is_argument((const char *const[]){"accum", "accum"}, 1) &&
		      scene_is_argument((const char *const[]){"accum", "return"}, 1) &&
		      !scene_is_argument((const char *const[]){"accum", "clear"}, 1),
	      "accum's op names are its argument on the command line");
	CHECK(scene_is_argument((const char *const[]){"freebuffers", "stencil"}, 1) &&
		      scene_is_argument((const char *const[]){"freebuffers", "mask"}, 1) &&
		      !scene_is_argument((const char *const[]){"freebuffers", "flood"}, 1),
	      "so are freebuffers' buffers");
	CHECK(scene_is_command("stencil") && scene_is_command("clearstencil") &&
		      scene_is_command("mask") && scene_is_command("clearmask") &&
		      scene_is_command("colorwrite") && scene_is_command("accum") &&
		      scene_is_command("motion") && scene_is_command("flood"),
	      "the new commands are commands");
}

static void test_free_buffers(void)
{
	CHECK(parse("freebuffers stencil") == 1 && cmd.u.buffers == RD_BUFFER_STENCIL, "stencil");
	CHECK(parse("freebuffers mask accum") == 1 &&
		      cmd.u.buffers == (RD_BUFFER_MASK | RD_BUFFER_ACCUM),
	      "mask accum");
	CHECK(parse("freebuffers all") == 1 && cmd.u.buffers == RD_BUFFER_ALL, "all");
	CHECK(parse("freebuffers depth stencil mask accum") == 1 && cmd.u.buffers == RD_BUFFER_ALL,
	      "the four are all");
}

/* p maps the pose back to tx, ty, degrees and scale within rounding. */
static bool pose_near(const struct rd_pose *p, double tx, double ty, double deg, double scale)
{
	return p->tx == tx && p->ty == ty && fabs(p->angle - deg * M_PI / 180) < 1e-15 &&
	       p->scale == scale;
}

static void test_motion(void)
{
	const struct rd_motion *m = &cmd.u.motion;

	CHECK(parse("motion 16 jitter seed=0x10 pivot=5.5,-2 from=1,2,-90,0.5 to=-3,4e2,360,2 "
		    "0 0 10 0 10 10 | 1 1 2 2 1 2") == 1 &&
		      cmd.op == SCENE_MOTION,
	      "parsed: %s", why);
	CHECK(m->samples == 16 && m->time == RD_TIME_JITTER && m->seed == 16 && m->pivot.x == 5.5 &&
		      m->pivot.y == -2,
	      "samples, time, seed, pivot");
	CHECK(pose_near(&m->from, 1, 2, -90, 0.5) && pose_near(&m->to, -3, 400, 360, 2),
	      "poses, angles in radians: %.17g %.17g", m->from.angle, m->to.angle);
	CHECK(cmd.ncontours == 2 && cmd.counts[0] == 3 && cmd.counts[1] == 3 && cmd.npts == 6 &&
		      cmd.pts[5].x == 1 && cmd.pts[5].y == 2,
	      "the polygon's contours");
	CHECK(parse("motion 1 regular 0 0 1 0 0 1") == 1 && m->samples == 1 &&
		      m->time == RD_TIME_REGULAR && m->seed == 0 && m->pivot.x == 0 &&
		      pose_near(&m->from, 0, 0, 0, 1) && pose_near(&m->to, 0, 0, 0, 1),
	      "defaults: seed 0, pivot 0,0, poses 0,0,0,1");
	CHECK(parse("motion 256 stochastic to=10,0,0,1 0 0 1 0 0 1") == 1 && m->samples == 256 &&
		      m->time == RD_TIME_STOCHASTIC && pose_near(&m->to, 10, 0, 0, 1),
	      "256 samples, stochastic");
	CHECK(refused_because("motion 0 regular 0 0 1 0 0 1", "1 .. 256"), "0 samples: %s", why);
	CHECK(refused_because("motion 257 regular 0 0 1 0 0 1", "1 .. 256"), "257 samples: %s", why);
	CHECK(refused_because("motion 4 smooth 0 0 1 0 0 1", "regular jitter stochastic"),
	      "unknown time: %s", why);
	CHECK(refused_because("motion 4 regular from=0,0,0 0 0 1 0 0 1", "TX,TY,ANGLE_DEG,SCALE"),
	      "three fields: %s", why);
	CHECK(refused_because("motion 4 regular to=0,0,0,1,1 0 0 1 0 0 1", "TX,TY,ANGLE_DEG,SCALE"),
	      "five fields: %s", why);
	CHECK(refused_because("motion 4 regular to=0,0,0,0 0 0 1 0 0 1", "> 0"), "scale 0: %s", why);
	CHECK(refused_because("motion 4 regular to=0,0,0,-1 0 0 1 0 0 1", "> 0"), "scale < 0: %s", why);
	CHECK(refused_because("motion 4 regular to=0,nan,0,1 0 0 1 0 0 1", "TX,TY"), "NaN: %s", why);
	CHECK(refused_because("motion 4 regular pivot=1 0 0 1 0 0 1", "X,Y"), "pivot: %s", why);
	CHECK(refused_because("motion 4 regular pivot=1,,2 0 0 1 0 0 1", "X,Y"), "empty field: %s", why);
	CHECK(refused_because("motion 4 regular speed=2 0 0 1 0 0 1", "seed=, pivot=, from= or to="),
	      "unknown key: %s", why);
	CHECK(refused_because("motion 4 regular seed=-1 0 0 1 0 0 1", "32-bit"), "seed: %s", why);
	CHECK(refused_because("motion 4 regular", "even, non-zero"), "no points: %s", why);
	CHECK(refused_because("motion 4 regular 0 0 1", "even, non-zero"), "odd: %s", why);
	CHECK(refused_because("motion 4", "SAMPLES"), "nothing: %s", why);
}

static void test_flood(void)
{
	CHECK(parse("flood 10,-20") == 1 && cmd.op == SCENE_FLOOD && cmd.u.flood.x == 10 &&
		      cmd.u.flood.y == -20 && cmd.u.flood.mode == RD_FLOOD_SEED &&
		      cmd.u.flood.connectivity == 4 && cmd.u.flood.tolerance == 0,
	      "defaults: seed, 4, tol 0");
	CHECK(parse("flood 0x10,2147483647 boundary=0x80ff0000 8 tol=255") == 1 &&
		      cmd.u.flood.x == 16 && cmd.u.flood.y == 2147483647 &&
		      cmd.u.flood.mode == RD_FLOOD_BOUNDARY && cmd.u.flood.boundary == 0x80ff0000 &&
		      cmd.u.flood.connectivity == 8 && cmd.u.flood.tolerance == 255,
	      "boundary, 8, tol 255");
	CHECK(parse("flood 1,1 boundary=0x00ff00") == 1 && cmd.u.flood.boundary == 0xff00ff00,
	      "an opaque boundary");
	CHECK(refused_because("flood 1,1 tol=256", "0 .. 255"), "tol 256: %s", why);
	CHECK(refused_because("flood 1,1 6", "boundary=COLOR, 4, 8 or tol=N"), "6: %s", why);
	CHECK(refused_because("flood 1,1 boundary=reed", "'reed': no such colour name"), "colour: %s", why);
	CHECK(refused_because("flood 1.5,1", "integers") && refused_because("flood 1", "integers") &&
		      refused_because("flood 2147483648,0", "integers") && refused_because("flood", "X,Y"),
	      "positions: %s", why);
}

int main(void)
{
	RUN(test_stencil);
	RUN(test_mask_and_color_write);
	RUN(test_accum);
	RUN(test_free_buffers);
	RUN(test_motion);
	RUN(test_flood);
	scene_cmd_finish(&cmd);
	return check_done();
}
