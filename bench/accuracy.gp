# SPDX-License-Identifier: MIT
# Error against run time: gnuplot -e "csv='IN.csv'; png='OUT.png'" accuracy.gp
# Left RMS, right max error, both in 1/255 and floored at 0.01 for the log axis.
# Circles are AA modes (labelled by mode) on the shape scenes and meshes,
# and temporal_aa's K aliased frames averaged (labelled K1 .. K64, exact);
# squares are texture filters, ours (tex_*) and cairo's GOOD, labelled by
# scale, their ms the time of 1920x1080 pixels' worth of the draw; triangles
# are motion blur (labelled by placement and instants), their ms a frame of
# 100 moving shapes.
set datafile separator ','
set terminal pngcairo size 1600,700 font ',10'
set output png
set logscale xy
set grid
set key top right
set xlabel 'median ms per 1920x1080 frame (texture filters: per 1920x1080 pixels drawn)'
scenes = 'triangles stars slivers polygons lines gouraud gouraud_persp temporal_aa'
filters = 'tex_nearest tex_bilinear tex_trilinear cairo_good'
motions = 'motion_translate motion_rotate'
atleast(v) = v > 0.01 ? v : 0.01
pick(s, col) = strcol(1) eq s ? atleast(column(col)) : NaN
set multiplot layout 1, 2
set ylabel 'RMS error (1/255)'
plot for [s in scenes] csv using 3:(pick(s, 4)) every ::1 with points pt 7 title s noenhanced, \
     for [s in filters] csv using 3:(pick(s, 4)) every ::1 with points pt 5 title s noenhanced, \
     for [s in motions] csv using 3:(pick(s, 4)) every ::1 with points pt 9 title s noenhanced, \
     csv using 3:(atleast($4)):2 every ::1 with labels font ',7' offset 0, 0.7 notitle
set ylabel 'max error (1/255)'
plot for [s in scenes] csv using 3:(pick(s, 5)) every ::1 with points pt 7 title s noenhanced, \
     for [s in filters] csv using 3:(pick(s, 5)) every ::1 with points pt 5 title s noenhanced, \
     for [s in motions] csv using 3:(pick(s, 5)) every ::1 with points pt 9 title s noenhanced, \
     csv using 3:(atleast($5)):2 every ::1 with labels font ',7' offset 0, 0.7 notitle
unset multiplot
