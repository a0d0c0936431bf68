# A vessel-sim sweep as a Kubernetes indexed Job: pod k (JOB_COMPLETION_INDEX, 0-based) runs
# `--shard k+1/N` and writes summary-(k+1)-of-N.csv to a volume every pod mounts; merge the
# N tables when the Job is complete:
#   vessel-sim sweep merge /runs/summary-*-of-4.csv --out /runs/summary.csv
# Not run by the tests (no Kubernetes here): tests/cluster/test_slurm_array.sh runs the same
# shards, requeue and merge on a real Slurm. Replace the image and the claim with your own.
apiVersion: batch/v1
kind: Job
metadata:
  name: vessel-sim-sweep
spec:
  completionMode: Indexed
  completions: 4          # N: the shards
  parallelism: 4
  backoffLimit: 8         # a pod lost or evicted starts again; --resume goes on where it stopped
  template:
    spec:
      restartPolicy: OnFailure
      # SIGTERM on eviction or deletion: the sweep starts no new run, stops the running
      # ones, keeps the rows done and exits 143; give it time to do so.
      terminationGracePeriodSeconds: 30
      containers:
        - name: sweep
          image: registry.example/vessel-sim:latest   # an image with vessel-sim and the sweep's files
          workingDir: /sim                             # the checkout's folder in the image
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec vessel-sim sweep examples/sweeps/otter_thruster_failure.yaml
              --shard $((JOB_COMPLETION_INDEX + 1))/4
              --resume /runs
              --jobs 1
          resources:
            requests: {cpu: "1", memory: 512Mi}
          volumeMounts:
            - {name: runs, mountPath: /runs}
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: vessel-sim-runs   # ReadWriteMany: every pod writes its shard's files there
