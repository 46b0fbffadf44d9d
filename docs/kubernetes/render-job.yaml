# Render a batch manifest as a Kubernetes Indexed Job: pod k renders shard k of N (N = completions), each into
# its own folder /data/out/shard-<k>/ on a shared volume; afterwards join them (docs/batch.md):
#   gesture batch merge -o /data/out/merged /data/out/shard-*
# Kubernetes sets JOB_COMPLETION_INDEX in every pod of an Indexed Job but not the number of completions, so the
# pod template passes it as GESTURE_SHARD_COUNT: keep it equal to spec.completions.
#
#   kubectl apply -f docs/kubernetes/render-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/gesture-batch
#
# The image: the repository's Containerfile (docs/image.md): gesture on PATH, its data in /opt/gesture, user
# gesture (uid 1000). Build it, push it to your registry and put its name in `image:` below:
#   podman build -f Containerfile -t registry.example.org/gesture:latest . && podman push registry.example.org/gesture:latest
# The manifest and the files it names live on the volume, which the pod's user must be able to write (fsGroup). A pod's exit status is gesture batch's (0 every item passed, 1 an item
# failed its timing check or errored, 2 bad manifest); backoffLimitPerIndex retries one index on its own, and a
# retried index resumes: items whose outputs are complete are skipped.
apiVersion: batch/v1
kind: Job
metadata:
  name: gesture-batch
spec:
  completionMode: Indexed
  completions: 4            # N shards ...
  parallelism: 4
  backoffLimitPerIndex: 1   # Kubernetes >= 1.29 (beta in 1.29, GA 1.33); drop it on older clusters
  maxFailedIndexes: 4
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsUser: 1000         # the image's user gesture
        runAsGroup: 1000
        runAsNonRoot: true
        fsGroup: 1000           # so the volume is writable by it
      containers:
        - name: render
          image: registry.example.org/gesture:latest   # your registry's copy of the Containerfile's image
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec gesture batch /data/renders.jsonl
              -o /data/out/shard-${JOB_COMPLETION_INDEX}
              --shard auto --jobs 2
          env:
            - name: GESTURE_SHARD_COUNT
              value: "4"            # ... must equal completions
          resources:
            requests:
              cpu: "2"              # = --jobs: one render process per CPU (OSMesa renders on the CPU)
              memory: 2Gi
            limits:
              memory: 4Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: gesture-data   # ReadWriteMany, shared by every pod
