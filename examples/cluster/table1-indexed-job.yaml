# The Table I study on Kubernetes: an Indexed Job runs one pod per shard (each reads its
# shard from JOB_COMPLETION_INDEX through `--shard auto/8`) into a shared volume (a
# ReadWriteMany claim `table1-results`); a second Job waits for the eight shards' CSVs and
# merges them (the merged table equals the one-process run). The mode is `designed`; for
# another, change `--mode` and the file names (`<mode>_shardKof8.csv`) in both Jobs.
#
#   kubectl apply -f examples/cluster/table1-indexed-job.yaml
#   kubectl wait --for=condition=complete job/table1-merge --timeout=2h
#   kubectl logs job/table1-merge
#
# The image is any with the workspace built: `cargo build --release -p push-examples
# --example table1` leaves the binary at /work/target/release/examples/table1.
apiVersion: batch/v1
kind: Job
metadata:
  name: table1-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: table1
          image: push-examples:latest
          command: ["/work/target/release/examples/table1"]
          args: ["--mode", "designed", "--trials", "500", "--seed", "1", "--threads", "2",
                 "--mismatch", "paper", "--shard", "auto/8", "--out", "/results"]
          resources:
            requests: {cpu: "2", memory: "1Gi"}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: table1-results}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: table1-merge
spec:
  template:
    spec:
      restartPolicy: OnFailure
      initContainers:
        # Waits until all eight shards have written their checks.
        - name: wait-for-shards
          image: busybox:1.36
          command: ["sh", "-c", "until [ $(ls /results/designed_shard*of8.csv 2>/dev/null | wc -l) -eq 8 ]; do sleep 10; done"]
          volumeMounts:
            - {name: results, mountPath: /results}
      containers:
        - name: merge
          image: push-examples:latest
          command: ["sh", "-c", "/work/target/release/examples/table1 --mode designed --out /results --merge /results/designed_shard*of8.csv"]
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: table1-results}
