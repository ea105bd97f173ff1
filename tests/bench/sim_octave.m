% Octave side of tests/bench/run: lsim of the system written by bench_sim with the same input
% over N steps of 1 ms, timed inside Octave.
function sim_octave(dir, N)
  pkg load control
  fid = fopen([dir "/sim_sys.txt"]);
  M = cell(1, 4);
  for k = 1:4
    sz = fscanf(fid, "%d", 2)'; M{k} = reshape(fscanf(fid, "%f", prod(sz)), sz(2), sz(1))';
  end
  fclose(fid);
  sys = ss(M{1}, M{2}, M{3}, M{4});
  m = columns(M{2}); k = (0:N-1)';
  U = 0.01 * sin(0.013 * k + (0:m-1)) + 0.003 * sin(0.17 * k);
  t = k * 1e-3;
  t0 = tic; y = lsim(sys, U, t); dt = toc(t0) / N * 1e6;
  printf("octave lsim: %d steps: %.4f us/step [y %.6g]\n", N, dt, y(end, 1));
end
