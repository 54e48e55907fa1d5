# The Table I study on Kubernetes: an Indexed Job runs one pod per shard (each reads its
# shard from JOB_COMPLETION_INDEX through `--shard auto/8`) into a shared volume (a
# ReadWriteMany claim `table1-results`); a second Job waits until the shards Job itself has
# completed (every shard succeeded: asked of the API server, so CSVs left from an earlier
# run, or a shard still writing, never start the merge) and merges them (the merged table
# equals the one-process run). If the shards Job fails, the merge fails at once. The mode
# is `designed`; for another, change `--mode` and the file names (`<mode>_shardKof8.csv`)
# in both Jobs. Delete both Jobs before applying the file again.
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
# The merge's right to read the shards Job's status, and nothing else.
apiVersion: v1
kind: ServiceAccount
metadata:
  name: table1-merge
---
apiVersion: rbac.authorization.k8s.io/v1
kind: Role
metadata:
  name: table1-read-jobs
rules:
  - apiGroups: ["batch"]
    resources: ["jobs"]
    verbs: ["get"]
---
apiVersion: rbac.authorization.k8s.io/v1
kind: RoleBinding
metadata:
  name: table1-merge-reads-jobs
subjects:
  - {kind: ServiceAccount, name: table1-merge}
roleRef:
  {apiGroup: rbac.authorization.k8s.io, kind: Role, name: table1-read-jobs}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: table1-merge
spec:
  backoffLimit: 0
  template:
    spec:
      serviceAccountName: table1-merge
      restartPolicy: Never
      initContainers:
        # Waits for the shards Job's Complete condition; its Failed condition ends the wait
        # (and the merge) with an error.
        - name: wait-for-shards
          image: bitnami/kubectl:1.31
          command:
            - sh
            - -c
            - |
              cond() { kubectl get job table1-shards -o jsonpath="{.status.conditions[?(@.type==\"$1\")].status}"; }
              until [ "$(cond Complete)" = True ]; do
                if [ "$(cond Failed)" = True ]; then echo "table1-shards failed: no merge" >&2; exit 1; fi
                sleep 10
              done
      containers:
        - name: merge
          image: push-examples:latest
          command: ["sh", "-c", "/work/target/release/examples/table1 --mode designed --out /results --merge /results/designed_shard*of8.csv"]
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: table1-results}
