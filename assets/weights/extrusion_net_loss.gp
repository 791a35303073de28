# gnuplot -e "log='assets/weights/extrusion_net_log.csv'; out='assets/weights/extrusion_net_loss.png'" assets/weights/extrusion_net_loss.gp
set terminal pngcairo size 800,480 font "DejaVu Sans,11" noenhanced
set output out
set datafile separator ","
set key top right
set xrange [0:*]
set grid
set title "extrusion_net.pt (light preset): training and validation loss"
set xlabel "step (batch 8)"
set ylabel "loss (BCE terms summed)"
set arrow from 9000, graph 0 to 9000, graph 1 nohead dt 2 lc rgb "gray"
set label "learning rate: cosine decay" at 9150, graph 0.55 tc rgb "gray"
plot log every ::1 using 1:2 with linespoints title "training (running average, 0.95 per step)", \
     log every ::1 using 1:3 with linespoints title "validation (64 samples, seed 1000001)"
